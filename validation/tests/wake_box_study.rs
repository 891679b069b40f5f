//! The wake-drag box study (issue 17): the isolated sphere's Cd at Re_p = 54 against the
//! box the scene is varied to, one run per setting, printed (the README's table). Ignored:
//! run it with
//!
//! ```text
//! H3_WAKE_BOX="width,upstream,downstream,cells[,spacing];..." \
//!   cargo test --release -p proppant-validation --test wake_box_study -- --ignored --nocapture
//! ```

use proppant_validation::benchmarks::wake_drag::{drags_in, WakeBox};
use proppant_validation::setups::resolved_scene::Lateral;

#[test]
#[ignore = "minutes per setting; measurements for the README"]
fn wake_drag_box_study() {
    let spec = std::env::var("H3_WAKE_BOX").unwrap_or_else(|_| "3,3,3,8;4,3,3,8;5,3,3,8".into());
    let speed = 54.0 * 0.003 / (1000.0 * 4.0e-4);
    let dynamic = 0.5 * 1000.0 * speed * speed * std::f64::consts::PI / 4.0 * 4.0e-4 * 4.0e-4;
    for setting in spec.split(';').filter(|s| !s.trim().is_empty()) {
        let v: Vec<f64> = setting
            .split(',')
            .map(|x| x.trim().parse().expect("numbers"))
            .collect();
        assert!(
            v.len() >= 4,
            "width,upstream,downstream,cells[,spacing]: {setting}"
        );
        let wake_box = WakeBox {
            width: v[0],
            upstream: v[1],
            downstream: v[2],
        };
        let spacing = v.get(4).copied();
        let start = std::time::Instant::now();
        let f = drags_in(wake_box, v[3], spacing, 1.5, Lateral::Periodic, usize::MAX).unwrap();
        let cd: Vec<String> = f.iter().map(|f| format!("{:.4}", f / dynamic)).collect();
        println!(
            "box W={} d, up {} d, down {} d, {} cells/d, spacing {:?}: Cd {} ({:.0} s)",
            v[0],
            v[1],
            v[2],
            v[3],
            spacing,
            cd.join(" "),
            start.elapsed().as_secs_f64()
        );
    }
}
