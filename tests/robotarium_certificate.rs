//! `[controller] safety = "robotarium"` against the Robotarium's own code: the Robotarium
//! Python simulator's `create_unicycle_barrier_certificate_with_boundary` (PyPI
//! `robotarium-python-simulator`, module `rps`, through `tools/robotarium-certificate`) and
//! swarmseg's certificate get the same poses and unicycle commands, 1,000 random cases of 2 to
//! 12 robots in the certificate's safe set, a quarter of them at the walls (within a centimetre
//! of the boundary the barrier keeps), and must give the same filtered commands:
//!
//! * to 10⁻⁵ when `cvxopt` solves the Robotarium's QP to 10⁻¹⁰ (the same QP, solved);
//! * to the Robotarium's own tolerance with the solver options it sets (relative and
//!   feasibility 10⁻², 50 iterations): its points' velocities within 0.02 m/s of ours, so the
//!   unicycle speed within 0.02 m/s and the turn rate within 0.02 / ℓ = 0.4 rad/s.

use crate::common;

use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};
use std::path::PathBuf;
use swarmseg::swarmseg_sim::filters::robotarium::Certificate;
use swarmseg::swarmseg_sim::spec::RobotariumSpec;

/// The Python that has the Robotarium's simulator, or `None` (skipped; a failure under CI).
fn python() -> Option<PathBuf> {
    common::outside_tool(
        "the Robotarium's certificate",
        "python3",
        "SWARMSEG_PYTHON",
        &["-c", "import rps.utilities.barrier_certificates, cvxopt"],
        common::PYTHON_TOOLS,
    )
}

/// One case: poses `[x, y, θ]` and commands `[v, ω]`.
struct Case {
    poses: Vec<[f64; 3]>,
    dxu: Vec<[f64; 2]>,
}

/// Robots in the certificate's safe set (their points `ℓ` ahead at least `r = 0.17` apart and
/// at least `r/2` inside the boundary), a quarter of them within 1 cm of that edge: the states a
/// run under the certificate is in. Commands anything the GRITSbot can be told.
fn cases(n: usize, seed: u64) -> Vec<Case> {
    let mut rng = SmallRng::seed_from_u64(seed);
    let pi = std::f64::consts::PI;
    let (ell, r) = (0.05, 0.17);
    let (xmax, ymax) = (1.6 - r / 2.0, 1.0 - r / 2.0);
    let mut out = Vec::new();
    while out.len() < n {
        let robots = rng.random_range(2..=12);
        let mut points: Vec<[f64; 2]> = Vec::new();
        let mut poses = Vec::new();
        while poses.len() < robots {
            let theta = rng.random_range(-pi..pi);
            let (mut x, mut y) = (rng.random_range(-xmax..xmax), rng.random_range(-ymax..ymax));
            if rng.random_bool(0.25) {
                // Within a centimetre of an edge of the safe set: at a wall.
                let side = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
                if rng.random_bool(0.5) {
                    x = side * (xmax - rng.random_range(0.0..0.01));
                } else {
                    y = side * (ymax - rng.random_range(0.0..0.01));
                }
            }
            if points.iter().any(|p| (p[0] - x).hypot(p[1] - y) < r + 1e-3) {
                continue;
            }
            points.push([x, y]);
            // The robot's centre, its point ℓ behind.
            poses.push([x - ell * theta.cos(), y - ell * theta.sin(), theta]);
        }
        let dxu = (0..robots)
            .map(|_| [rng.random_range(-0.2..0.2), rng.random_range(-pi..pi)])
            .collect();
        out.push(Case { poses, dxu });
    }
    out
}

#[test]
fn our_certificate_gives_the_robotariums_commands() {
    let Some(python) = python() else { return };
    let cases = cases(1000, 2020);
    let dir = common::root().join("target/robotarium-certificate");
    std::fs::create_dir_all(&dir).unwrap();
    let json: Vec<serde_json::Value> = cases
        .iter()
        .map(|c| serde_json::json!({ "poses": c.poses, "dxu": c.dxu }))
        .collect();
    let (input, output) = (dir.join("cases.json"), dir.join("robotarium.json"));
    std::fs::write(&input, serde_json::to_string(&json).unwrap()).unwrap();
    let run = std::process::Command::new(python)
        .arg(common::root().join("tools/robotarium-certificate"))
        .args([&input, &output])
        .output()
        .expect("python runs");
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let theirs: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&output).unwrap()).unwrap();
    let ours = Certificate::new(RobotariumSpec {
        gain: 100.0,
        safety_radius: 0.12,
        projection_distance: 0.05,
        magnitude_limit: 0.2,
        boundary: [-1.6, 1.6, -1.0, 1.0],
    });
    let (mut tight_worst, mut loose_worst, mut changed) = ([0.0f64; 2], [0.0f64; 2], 0);
    for (k, case) in cases.iter().enumerate() {
        let mut dxu = case.dxu.clone();
        ours.certify(&case.poses, &mut dxu)
            .unwrap_or_else(|_| panic!("case {k}: our QP failed"));
        changed += usize::from(dxu != case.dxu);
        for (set, worst) in [
            ("tight", &mut tight_worst),
            ("robotarium", &mut loose_worst),
        ] {
            let theirs = &theirs[set][k];
            assert!(!theirs.is_null(), "case {k}: cvxopt failed ({set})");
            for (i, ours) in dxu.iter().enumerate() {
                for c in 0..2 {
                    let d = (ours[c] - theirs[i][c].as_f64().unwrap()).abs();
                    worst[c] = worst[c].max(d);
                }
            }
        }
    }
    println!(
        "{changed} of {} cases changed; largest difference from cvxopt at 1e-10: {:.1e} m/s, \
         {:.1e} rad/s; from the Robotarium's options: {:.1e} m/s, {:.1e} rad/s",
        cases.len(),
        tight_worst[0],
        tight_worst[1],
        loose_worst[0],
        loose_worst[1]
    );
    assert!(
        changed > 500,
        "the cases exercise the barriers: {changed} changed"
    );
    assert!(
        tight_worst[0] < 1e-5 && tight_worst[1] < 1e-5,
        "{tight_worst:?}"
    );
    assert!(
        loose_worst[0] < 0.02 && loose_worst[1] < 0.4,
        "{loose_worst:?}"
    );
}
