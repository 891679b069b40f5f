//! A scene allocates only what it names: a DEM-only scene builds no grid, and its
//! peak heap use does not grow with a domain (and so a grid) a billion times larger.
//! Measured with a counting global allocator; this binary has one test so no other
//! thread allocates meanwhile.

use proppant::scene::{build, Scene};
use std::alloc::{GlobalAlloc, Layout, System};
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static CURRENT: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let now = CURRENT.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(now, Ordering::Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        CURRENT.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Peak bytes above the starting level while building the scene and taking 300 steps.
fn peak_bytes_of(scene: &Scene) -> (usize, proppant::scene::BuildReport) {
    let base = CURRENT.load(Ordering::Relaxed);
    PEAK.store(base, Ordering::Relaxed);
    let mut sim = build(scene, Path::new("memory.toml")).unwrap();
    sim.run_steps(300).unwrap();
    let report = *sim.report();
    drop(sim);
    (PEAK.load(Ordering::Relaxed) - base, report)
}

fn drop_scene(edge: f64) -> Scene {
    let text = format!(
        r#"
[domain]
size = [{edge}, {edge}, {edge}]
[[materials]]
name = "sand"
density = 2600.0
youngs_modulus = 5e6
poisson_ratio = 0.3
restitution = 0.9
friction = 0.6
[[particles]]
material = "sand"
diameter = 5e-4
placement = "lattice"
count = 27
region = {{ min = [0.0, 0.0, 0.0], max = [4e-3, 4e-3, 4e-3] }}
[[walls]]
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
material = "sand"
[time]
end = 0.01
"#
    );
    Scene::from_toml_str(&text, "memory.toml").unwrap()
}

#[test]
fn a_dem_only_scene_allocates_no_grid_and_its_memory_ignores_the_domain_size() {
    // rayon's pool allocates on first use: warm it up outside the measurement
    let _ = peak_bytes_of(&drop_scene(8e-3));
    let (small, report_small) = peak_bytes_of(&drop_scene(8e-3));
    // 8 m box: a grid at the 1.6 mm cells of the examples would have 1.25e11 cells
    let (large, report_large) = peak_bytes_of(&drop_scene(8.0));
    for r in [report_small, report_large] {
        assert_eq!(r.fluid_cells, 0);
        assert_eq!(r.fluid_bytes, 0);
        assert!(r.has_dem);
        assert_eq!(r.particle_count, 27);
    }
    eprintln!("peak heap: 8 mm box {small} B, 8 m box {large} B");
    assert!(small > 0);
    // the same particles in a 1e9 x larger box: within 64 KiB (allocator noise, the
    // DEM cell list is capped by the particle count)
    assert!(
        large <= small + 64 * 1024,
        "peak heap grew from {small} B to {large} B with the domain size"
    );
    // and it is small in absolute terms: 27 particles and their lists, well under 1 MiB
    assert!(small < 1 << 20, "{small} B");
}
