//! `kinematics::jacobian` (one pass, no list of frames) is exactly `jacobian_into` of the
//! frames of `forward_kinematics` at the origin of frame `n`.

mod common;

use oracle::faer::Mat;
use oracle::kinematics::{forward_kinematics, jacobian, jacobian_into, point_jacobian, LinkPoint};
use oracle::vec3::Vec3;

#[test]
fn jacobian_is_jacobian_into_of_the_frames_bit_for_bit() {
    let mut rng = common::Rng(7);
    for robot in common::robots() {
        let chain = robot.chain();
        let n = chain.dof();
        for _ in 0..20 {
            let q = rng.vector(n, -3.0, 3.0);
            let frames = forward_kinematics(chain, &q).unwrap();
            let mut want = Mat::zeros(6, n);
            jacobian_into(chain, &frames, n, frames[n].pos, want.as_mut());
            assert_eq!(jacobian(chain, &q).unwrap(), want, "n = {n}, q = {q:?}");
            let tip = LinkPoint {
                link: n,
                local: Vec3([0.0; 3]),
            };
            assert_eq!(point_jacobian(chain, &q, tip).unwrap(), want);
        }
    }
}

#[test]
fn jacobian_checks_its_input() {
    let robot = &common::robots()[4];
    let n = robot.dof();
    assert!(jacobian(robot.chain(), &vec![0.0; n + 1]).is_err());
    let mut q = vec![0.0; n];
    q[1] = f64::NAN;
    assert!(jacobian(robot.chain(), &q).is_err());
}
