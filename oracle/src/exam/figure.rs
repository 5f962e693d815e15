//! SVG drawings of planar configurations: links, joints, an obstacle, marked points and
//! velocity arrows (the exam's Figure 1, which the text refers to but does not contain,
//! and the counterexamples of the grading report).

use crate::chain::Chain;
use crate::clearance::Obstacle;
use crate::error::Result;
use crate::kinematics::forward_kinematics;

/// A velocity drawn at a point (scaled by [`Scene::arrow_scale`]).
#[derive(Clone, Debug)]
pub struct Arrow {
    /// Tail `(x, y)` (m), base frame.
    pub at: [f64; 2],
    /// Velocity `(ẋ, ẏ)` (m/s); a non-finite one is not drawn.
    pub vector: [f64; 2],
    /// Text at the head.
    pub label: String,
    /// SVG colour (`"#27ae60"`).
    pub color: &'static str,
}

/// A planar scene.
#[derive(Clone, Debug, Default)]
pub struct Scene {
    /// Caption at the top left.
    pub title: String,
    /// Joint positions `O_0 … O_n` of each arm drawn (solid, then dashed).
    pub arms: Vec<Vec<[f64; 2]>>,
    /// Circle `(centre (x, y), radius)` (m).
    pub obstacle: Option<([f64; 2], f64)>,
    /// Marked points `((x, y), label, SVG colour)`.
    pub points: Vec<([f64; 2], String, &'static str)>,
    /// Velocity arrows.
    pub arrows: Vec<Arrow>,
    /// Metres of arrow per unit of velocity.
    pub arrow_scale: f64,
}

impl Scene {
    /// A scene with the arm of `chain` at `q` (planar projection `x, y`).
    pub fn with_arm(title: &str, chain: &Chain, q: &[f64], obstacle: Option<&Obstacle>) -> Result<Scene> {
        let frames = forward_kinematics(chain, q)?;
        Ok(Scene {
            title: title.to_string(),
            arms: vec![frames.iter().map(|f| [f.pos[0], f.pos[1]]).collect()],
            obstacle: obstacle.map(|o| ([o.center[0], o.center[1]], o.radius)),
            arrow_scale: 0.5,
            ..Scene::default()
        })
    }

    /// The SVG document (600×600 px, y up).
    pub fn to_svg(&self) -> String {
        let mut pts: Vec<[f64; 2]> = self.arms.iter().flatten().copied().collect();
        if let Some((c, r)) = self.obstacle {
            pts.extend([[c[0] - r, c[1] - r], [c[0] + r, c[1] + r]]);
        }
        pts.extend(self.points.iter().map(|p| p.0));
        for a in &self.arrows {
            pts.push(a.at);
            pts.push([a.at[0] + self.arrow_scale * a.vector[0], a.at[1] + self.arrow_scale * a.vector[1]]);
        }
        let finite: Vec<[f64; 2]> = pts.into_iter().filter(|p| p[0].is_finite() && p[1].is_finite()).collect();
        let (mut lo, mut hi) = ([-0.5f64, -0.5f64], [0.5f64, 0.5f64]);
        for p in &finite {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let span = (hi[0] - lo[0]).max(hi[1] - lo[1]) * 1.15;
        let mid = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0];
        let size = 600.0;
        let px = |p: [f64; 2]| ((p[0] - mid[0]) / span * size + size / 2.0, size / 2.0 - (p[1] - mid[1]) / span * size);
        let len = |l: f64| l / span * size;
        let mut s = format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{size}\" height=\"{}\" viewBox=\"0 0 {size} {}\" font-family=\"sans-serif\" font-size=\"13\">\n\
             <defs><marker id=\"head\" markerUnits=\"userSpaceOnUse\" markerWidth=\"12\" markerHeight=\"10\" refX=\"11\" refY=\"5\" orient=\"auto\"><path d=\"M0,0 L12,5 L0,10 z\" fill=\"context-stroke\"/></marker></defs>\n\
             <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"10\" y=\"20\" font-size=\"15\">{}</text>\n",
            size + 30.0,
            size + 30.0,
            escape(&self.title)
        );
        let (ox, oy) = px([0.0, 0.0]);
        s.push_str(&format!("<line x1=\"0\" y1=\"{oy:.1}\" x2=\"{size}\" y2=\"{oy:.1}\" stroke=\"#ddd\"/><line x1=\"{ox:.1}\" y1=\"0\" x2=\"{ox:.1}\" y2=\"{size}\" stroke=\"#ddd\"/>\n"));
        if let Some((c, r)) = self.obstacle {
            let (cx, cy) = px(c);
            s.push_str(&format!("<circle cx=\"{cx:.1}\" cy=\"{cy:.1}\" r=\"{:.1}\" fill=\"#f4c7c3\" stroke=\"#c0392b\"/>\n", len(r)));
            s.push_str(&format!("<text x=\"{:.1}\" y=\"{:.1}\" fill=\"#c0392b\">obstacle</text>\n", cx + 4.0, cy));
        }
        for (k, arm) in self.arms.iter().enumerate() {
            let path: Vec<String> = arm.iter().map(|p| px(*p)).map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
            let dash = if k == 0 { "" } else { " stroke-dasharray=\"6,4\"" };
            s.push_str(&format!("<polyline points=\"{}\" fill=\"none\" stroke=\"#34495e\" stroke-width=\"5\" stroke-linejoin=\"round\"{dash}/>\n", path.join(" ")));
            for (i, p) in arm.iter().enumerate() {
                let (x, y) = px(*p);
                let fill = if i + 1 == arm.len() { "#34495e" } else { "white" };
                s.push_str(&format!("<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"5\" fill=\"{fill}\" stroke=\"#34495e\" stroke-width=\"2\"/>\n"));
            }
        }
        for (p, label, color) in &self.points {
            let (x, y) = px(*p);
            s.push_str(&format!("<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"4\" fill=\"{color}\"/><text x=\"{:.1}\" y=\"{:.1}\" fill=\"{color}\">{}</text>\n", x + 6.0, y - 6.0, escape(label)));
        }
        for a in &self.arrows {
            if !(a.vector[0].is_finite() && a.vector[1].is_finite()) {
                continue;
            }
            let (x1, y1) = px(a.at);
            let (x2, y2) = px([a.at[0] + self.arrow_scale * a.vector[0], a.at[1] + self.arrow_scale * a.vector[1]]);
            s.push_str(&format!(
                "<line x1=\"{x1:.1}\" y1=\"{y1:.1}\" x2=\"{x2:.1}\" y2=\"{y2:.1}\" stroke=\"{}\" stroke-width=\"2.5\" marker-end=\"url(#head)\"/><text x=\"{:.1}\" y=\"{:.1}\" fill=\"{}\">{}</text>\n",
                a.color,
                x2 + 4.0,
                y2 + 4.0,
                a.color,
                escape(&a.label)
            ));
        }
        s.push_str(&format!("<text x=\"10\" y=\"{:.0}\" fill=\"#777\">arrows: {} m per m/s; grid lines through the base</text>\n</svg>\n", size + 22.0, self.arrow_scale));
        s
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// The exam's Figure 1 from an Exercise-1 fixture: the arm at `q₀`, the obstacle, `P_m`,
/// `O_m`, the task velocity `v_e` at `P_e`, and the velocities of `P_m` under PG and TP (B).
pub fn ex1_figure(f: &super::ex1::Ex1Fixture) -> Result<String> {
    let s = super::ex1::solve(f)?;
    let chain = Chain::planar(&f.robot.link_lengths)?;
    let obstacle = Obstacle::new(crate::vec3::Vec3([f.obstacle.center[0], f.obstacle.center[1], 0.0]), f.obstacle.radius)?;
    let mut scene = Scene::with_arm("Exercise 1: the planar arm, the obstacle and the velocities", &chain, &s.q0, Some(&obstacle))?;
    let p = |c: &faer::Col<f64>| [c[0], c[1]];
    scene.points.push((p(&s.pe), "P_e".into(), "#2c3e50"));
    scene.points.push((p(&s.pm), "P_m".into(), "#8e44ad"));
    scene.points.push((p(&s.om), "O_m".into(), "#c0392b"));
    scene.arrows.push(Arrow { at: p(&s.pe), vector: [f.task.ve[0], f.task.ve[1]], label: "v_e".into(), color: "#27ae60" });
    scene.arrows.push(Arrow { at: p(&s.pm), vector: p(&s.vm), label: "v_m = J_m q̇_PG".into(), color: "#2980b9" });
    scene.arrows.push(Arrow { at: p(&s.pm), vector: p(&s.vm_b), label: "v_m,B (desired)".into(), color: "#e67e22" });
    scene.arrows.push(Arrow { at: p(&s.pm), vector: p(&s.vm_check_b), label: "J_m q̇_TP,B".into(), color: "#d35400" });
    Ok(scene.to_svg())
}
