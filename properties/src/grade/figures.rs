//! Drawings of failing planar cases: the arm, the obstacle, and the velocities the
//! submission commands against the ones the oracle expects.

use super::run::Figure;
use crate::contract::Submission;
use crate::strategies::exam::Ex4Case;
use crate::strategies::{ClearanceCase, PgCase, TpCase};
use crate::theorems::ex2::Ex2Case;
use oracle::exam::figure::{Arrow, Scene};
use oracle::redundancy::RankPolicy;

fn planar_tip(scene: &Scene) -> [f64; 2] {
    *scene.arms[0].last().expect("an arm has joints")
}

impl Figure for PgCase {
    fn figure(&self, s: &(dyn Submission + Send + Sync)) -> Option<String> {
        if self.arm.task_rows != 2 {
            return None;
        }
        let mut scene = Scene::with_arm("Projected Gradient: commanded vs expected end-effector velocity", &self.arm.chain, &self.arm.q, None).ok()?;
        let tip = planar_tip(&scene);
        let expected = oracle::redundancy::projected_gradient(self.j.as_ref(), &self.v, self.alpha, &self.grad, RankPolicy::default()).ok()?.qdot;
        let ve = &self.j * &expected;
        scene.arrows.push(Arrow { at: tip, vector: [ve[0], ve[1]], label: "expected J q̇_PG = v".into(), color: "#27ae60" });
        if let Ok(got) = s.projected_gradient(self.j.as_ref(), &self.v, self.alpha, &self.grad) {
            if got.nrows() == self.j.ncols() {
                let vg = &self.j * &got;
                scene.arrows.push(Arrow { at: tip, vector: [vg[0], vg[1]], label: "submission's J q̇_PG".into(), color: "#c0392b" });
            }
        }
        Some(scene.to_svg())
    }
}

impl Figure for TpCase {
    fn figure(&self, s: &(dyn Submission + Send + Sync)) -> Option<String> {
        if self.arm.task_rows != 2 {
            return None;
        }
        let mut scene = Scene::with_arm("Task Priority: velocities of P_e and of the second-task point", &self.arm.chain, &self.arm.q, None).ok()?;
        let tip = planar_tip(&scene);
        let frames = oracle::kinematics::forward_kinematics(&self.arm.chain, &self.arm.q).ok()?;
        let p = frames[self.point.link].apply(self.point.local);
        let p2 = [p[0], p[1]];
        scene.points.push((p2, "P₂".into(), "#8e44ad"));
        let expected = oracle::redundancy::task_priority_two(self.j1.as_ref(), &self.v1, self.j2.as_ref(), &self.v2, RankPolicy::default()).ok()?.qdot;
        let (e1, e2) = (&self.j1 * &expected, &self.j2 * &expected);
        scene.arrows.push(Arrow { at: tip, vector: [e1[0], e1[1]], label: "expected at P_e".into(), color: "#27ae60" });
        scene.arrows.push(Arrow { at: p2, vector: [e2[0], e2[1]], label: "expected at P₂".into(), color: "#27ae60" });
        if let Ok(got) = s.task_priority(self.j1.as_ref(), &self.v1, self.j2.as_ref(), &self.v2) {
            if got.nrows() == self.j1.ncols() {
                let (g1, g2) = (&self.j1 * &got, &self.j2 * &got);
                scene.arrows.push(Arrow { at: tip, vector: [g1[0], g1[1]], label: "submission at P_e".into(), color: "#c0392b" });
                scene.arrows.push(Arrow { at: p2, vector: [g2[0], g2[1]], label: "submission at P₂".into(), color: "#c0392b" });
            }
        }
        Some(scene.to_svg())
    }
}

impl Figure for ClearanceCase {
    fn figure(&self, s: &(dyn Submission + Send + Sync)) -> Option<String> {
        if !self.chain.is_planar() || self.obstacle.center[2] != 0.0 {
            return None;
        }
        let mut scene = Scene::with_arm("Clearance: closest points (oracle vs submission)", &self.chain, &self.q, Some(&self.obstacle)).ok()?;
        let clr = oracle::clearance::clearance(&self.chain, &self.q, &self.obstacle).ok()?;
        scene.points.push(([clr.closest.position[0], clr.closest.position[1]], "P_m (oracle)".into(), "#27ae60"));
        scene.points.push(([clr.obstacle_point[0], clr.obstacle_point[1]], "O_m".into(), "#c0392b"));
        if let Ok(got) = s.clearance(&self.chain, &self.q, &self.obstacle) {
            scene.points.push(([got.closest_point[0], got.closest_point[1]], "P_m (submission)".into(), "#e67e22"));
        }
        Some(scene.to_svg())
    }
}

impl Figure for crate::strategies::Arm {}
impl Figure for Ex2Case {}
impl Figure for crate::strategies::RobotCase {}
impl Figure for crate::strategies::PowerCase {}
impl Figure for Ex4Case {}
