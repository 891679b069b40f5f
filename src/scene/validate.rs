//! Range checks on a parsed scene. Each refusal names the file, the field
//! (as a TOML path), the value and the allowed range.

use super::schema::*;
use crate::{Error, Result};

struct Checker<'a> {
    file: &'a str,
}

impl Checker<'_> {
    fn err(&self, field: &str, value: impl ToString, allowed: &str) -> Error {
        Error::invalid(format!("{}: {}", self.file, field), value, allowed)
    }
    fn positive(&self, field: &str, v: f64) -> Result<()> {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(self.err(field, v, "a finite value > 0"))
        }
    }
    fn finite3(&self, field: &str, v: [f64; 3]) -> Result<()> {
        if v.iter().all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err(self.err(field, format!("{v:?}"), "finite components"))
        }
    }
    fn inside(&self, field: &str, p: [f64; 3], d: &Domain) -> Result<()> {
        self.finite3(field, p)?;
        for a in 0..3 {
            let (lo, hi) = (d.origin[a], d.origin[a] + d.size[a]);
            if p[a] < lo || p[a] > hi {
                return Err(self.err(
                    field,
                    format!("{p:?}"),
                    &format!(
                        "inside the domain [{:?}, {:?}]",
                        d.origin,
                        add(d.origin, d.size)
                    ),
                ));
            }
        }
        Ok(())
    }
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// Check every range a scene can get wrong, section by section in the order of the file.
/// `file` names the scene in messages.
pub fn validate(scene: &Scene, file: &str) -> Result<()> {
    let c = Checker { file };
    validate_domain(&c, scene)?;
    let names = validate_materials(&c, scene)?;
    validate_fluid(&c, scene)?;
    let (smallest_diameter, largest_diameter) = validate_particles(&c, scene, &names)?;
    validate_walls(&c, scene, &names, largest_diameter)?;
    validate_coupling(&c, scene, smallest_diameter)?;
    validate_time_and_output(&c, scene)
}

/// `[domain]`, `gravity` and `[dem]`.
fn validate_domain(c: &Checker, scene: &Scene) -> Result<()> {
    let d = &scene.domain;
    for (a, name) in ["domain.size[0]", "domain.size[1]", "domain.size[2]"]
        .iter()
        .enumerate()
    {
        c.positive(name, d.size[a])?;
    }
    c.finite3("domain.origin", d.origin)?;
    c.finite3("gravity", scene.gravity)?;
    if let Some(dem) = &scene.dem {
        validate_dem(c, dem)?;
    }

    Ok(())
}

/// `[[materials]]`: their ranges and distinct names; returns the names.
fn validate_materials<'s>(c: &Checker, scene: &'s Scene) -> Result<Vec<&'s str>> {
    let mut names: Vec<&str> = Vec::new();
    for (k, m) in scene.materials.iter().enumerate() {
        let f = |s: &str| format!("materials[{k}].{s}");
        if names.contains(&m.name.as_str()) {
            return Err(c.err(&f("name"), &m.name, "a name not used by another material"));
        }
        names.push(&m.name);
        c.positive(&f("density"), m.density)?;
        c.positive(&f("youngs_modulus"), m.youngs_modulus)?;
        if !(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5) {
            return Err(c.err(&f("poisson_ratio"), m.poisson_ratio, "(-1, 0.5)"));
        }
        if !(m.restitution > 0.05 && m.restitution <= 1.0) {
            return Err(c.err(
                &f("restitution"),
                m.restitution,
                "(0.05, 1] (LIGGGHTS' range)",
            ));
        }
        if !(m.friction.is_finite() && m.friction >= 0.0) {
            return Err(c.err(&f("friction"), m.friction, "a finite value >= 0"));
        }
        if !(m.rolling_friction.is_finite() && m.rolling_friction >= 0.0) {
            return Err(c.err(
                &f("rolling_friction"),
                m.rolling_friction,
                "a finite value >= 0",
            ));
        }
    }
    Ok(names)
}

/// Refuse a material name that no `[[materials]]` entry has.
fn material_known(c: &Checker, names: &[&str], field: &str, name: &str) -> Result<()> {
    if names.contains(&name) {
        Ok(())
    } else {
        Err(c.err(
            field,
            name,
            &format!("one of the [[materials]] names {names:?}"),
        ))
    }
}

/// `[fluid]` and its boundary faces.
fn validate_fluid(c: &Checker, scene: &Scene) -> Result<()> {
    let d = &scene.domain;
    if let Some(fl) = &scene.fluid {
        c.positive("fluid.density", fl.density)?;
        c.positive("fluid.viscosity", fl.viscosity)?;
        c.positive("fluid.cell_size", fl.cell_size)?;
        crate::fluid::Grid::covering(d.size, fl.cell_size, d.origin).map_err(|_| {
            c.err(
                "fluid.cell_size",
                fl.cell_size,
                &format!(
                    "a cell size that divides every domain length {:?} into whole cells",
                    d.size
                ),
            )
        })?;
        let b = &fl.boundary;
        for (axis, lo, hi) in [
            ("x", &b.x_min, &b.x_max),
            ("y", &b.y_min, &b.y_max),
            ("z", &b.z_min, &b.z_max),
        ] {
            let lo_p = matches!(lo, FluidBoundary::Periodic);
            let hi_p = matches!(hi, FluidBoundary::Periodic);
            if lo_p != hi_p {
                return Err(c.err(
                    &format!("fluid.boundary.{axis}_min / {axis}_max"),
                    "periodic on one face only",
                    "periodic on both faces or on neither",
                ));
            }
        }
        for (face, bc) in [
            ("x_min", &b.x_min),
            ("x_max", &b.x_max),
            ("y_min", &b.y_min),
            ("y_max", &b.y_max),
            ("z_min", &b.z_min),
            ("z_max", &b.z_max),
        ] {
            match bc {
                FluidBoundary::Inlet { mean_velocity, .. } if !mean_velocity.is_finite() => {
                    return Err(c.err(
                        &format!("fluid.boundary.{face}.mean_velocity"),
                        mean_velocity,
                        "a finite speed [m/s]",
                    ))
                }
                FluidBoundary::NoSlip { velocity } => {
                    c.finite3(&format!("fluid.boundary.{face}.velocity"), *velocity)?;
                    let normal = match face.as_bytes()[0] {
                        b'x' => 0,
                        b'y' => 1,
                        _ => 2,
                    };
                    if velocity[normal] != 0.0 {
                        return Err(c.err(
                            &format!("fluid.boundary.{face}.velocity"),
                            format!("{velocity:?}"),
                            "a tangential velocity: its component normal to the face zero",
                        ));
                    }
                }
                FluidBoundary::FixedPressure { pressure } if !pressure.is_finite() => {
                    return Err(c.err(
                        &format!("fluid.boundary.{face}.pressure"),
                        pressure,
                        "a finite pressure [Pa]",
                    ))
                }
                _ => {}
            }
        }
        if let Some(u) = fl.mean_velocity {
            c.finite3("fluid.mean_velocity", u)?;
        }
        if let Some(u) = fl.initial_velocity {
            c.finite3("fluid.initial_velocity", u)?;
        }
        match fl.initial {
            Some(_) if fl.initial_velocity.is_some() => {
                return Err(c.err(
                    "fluid.initial",
                    "given with fluid.initial_velocity",
                    "one initial flow: initial_velocity (uniform) or initial",
                ))
            }
            Some(InitialFlow::TaylorGreen { speed }) => {
                c.positive("fluid.initial.speed", speed)?;
                if d.size[0] != d.size[1] {
                    return Err(c.err(
                        "fluid.initial (taylor-green)",
                        format!("domain.size = {:?}", d.size),
                        "a square x-y domain (size[0] = size[1], the vortex period)",
                    ));
                }
            }
            None => {}
        }
        for (k, b) in fl.solids.iter().enumerate() {
            let field = format!("fluid.solids[{k}]");
            c.finite3(&format!("{field}.min"), b.min)?;
            c.finite3(&format!("{field}.max"), b.max)?;
            if (0..3).any(|a| b.min[a] >= b.max[a]) {
                return Err(c.err(
                    &field,
                    format!("min = {:?}, max = {:?}", b.min, b.max),
                    "min < max on every axis",
                ));
            }
        }
    }

    Ok(())
}

/// `[[particles]]` groups; returns the smallest and largest diameters (for the resolved
/// coupling's cells per diameter and a fracture's aperture).
fn validate_particles(c: &Checker, scene: &Scene, names: &[&str]) -> Result<(f64, f64)> {
    let d = &scene.domain;
    let mut smallest_diameter = f64::INFINITY;
    let mut largest_diameter: f64 = 0.0;
    for (k, g) in scene.particles.iter().enumerate() {
        let f = |s: &str| format!("particles[{k}].{s}");
        material_known(c, names, &f("material"), &g.material)?;
        match (g.diameter, g.diameter_range) {
            (Some(dia), None) => {
                c.positive(&f("diameter"), dia)?;
                smallest_diameter = smallest_diameter.min(dia);
                largest_diameter = largest_diameter.max(dia);
            }
            (None, Some([lo, hi])) => {
                c.positive(&f("diameter_range[0]"), lo)?;
                c.positive(&f("diameter_range[1]"), hi)?;
                if lo > hi {
                    return Err(c.err(
                        &f("diameter_range"),
                        format!("[{lo}, {hi}]"),
                        "[min, max] with min <= max",
                    ));
                }
                smallest_diameter = smallest_diameter.min(lo);
                largest_diameter = largest_diameter.max(hi);
            }
            _ => {
                return Err(c.err(
                    &f("diameter"),
                    "both or neither of diameter / diameter_range",
                    "exactly one of diameter, diameter_range",
                ))
            }
        }
        if let Some(r) = &g.region {
            c.inside(&f("region.min"), r.min, d)?;
            c.inside(&f("region.max"), r.max, d)?;
            for a in 0..3 {
                if r.min[a] >= r.max[a] {
                    return Err(c.err(
                        &f("region"),
                        format!("{:?} .. {:?}", r.min, r.max),
                        "min < max on every axis",
                    ));
                }
            }
        }
        c.finite3(&f("velocity"), g.velocity)?;
        if g.fixed && g.velocity != [0.0; 3] {
            return Err(c.err(
                &f("velocity"),
                format!("{:?} with fixed = true", g.velocity),
                "[0.0, 0.0, 0.0]: a fixed particle does not move",
            ));
        }
        match g.placement {
            Placement::Explicit => {
                if g.positions.is_empty() {
                    return Err(c.err(
                        &f("positions"),
                        "[]",
                        "at least one [x, y, z] for placement = \"explicit\"",
                    ));
                }
                for (i, p) in g.positions.iter().enumerate() {
                    c.inside(&f(&format!("positions[{i}]")), *p, d)?;
                }
            }
            Placement::Lattice | Placement::Random | Placement::RandomDense => {
                match (g.count, g.volume_fraction) {
                    (Some(n), None) => {
                        if n == 0 {
                            return Err(c.err(&f("count"), n, "an integer >= 1"));
                        }
                    }
                    (None, Some(phi)) => {
                        if g.placement == Placement::RandomDense {
                            let most = super::packing::MAX_VOLUME_FRACTION;
                            if !(phi > 0.0 && phi <= most) {
                                return Err(c.err(
                                    &f("volume_fraction"),
                                    phi,
                                    &format!("(0, {most}] for placement = \"random-dense\""),
                                ));
                            }
                        } else if !(phi > 0.0 && phi <= 0.74) {
                            return Err(c.err(&f("volume_fraction"), phi, "(0, 0.74]"));
                        }
                    }
                    _ => {
                        return Err(c.err(
                            &f("count"),
                            "both or neither of count / volume_fraction",
                            "exactly one of count, volume_fraction",
                        ))
                    }
                }
            }
        }
    }

    Ok((smallest_diameter, largest_diameter))
}

/// `[[walls]]`.
fn validate_walls(c: &Checker, scene: &Scene, names: &[&str], largest_diameter: f64) -> Result<()> {
    let d = &scene.domain;
    for (k, w) in scene.walls.iter().enumerate() {
        let f = |s: &str| format!("walls[{k}].{s}");
        match w {
            Wall::Plane {
                point,
                normal,
                material,
                velocity,
            } => {
                material_known(c, names, &f("material"), material)?;
                c.inside(&f("point"), *point, d)?;
                c.finite3(&f("velocity"), *velocity)?;
                let n2 = normal.iter().map(|x| x * x).sum::<f64>();
                if !(n2.is_finite() && n2 > 0.0) {
                    return Err(c.err(
                        &f("normal"),
                        format!("{normal:?}"),
                        "a non-zero finite vector",
                    ));
                }
            }
            Wall::RoughFracture {
                fractal_dimension,
                rms_height,
                aperture,
                element_size,
                material,
                smoothing_factor,
                ..
            } => {
                material_known(c, names, &f("material"), material)?;
                if !(*smoothing_factor > 0.0 && *smoothing_factor <= 1.0) {
                    return Err(c.err(&f("smoothing_factor"), smoothing_factor, "(0, 1]"));
                }
                if !(*fractal_dimension > 2.0 && *fractal_dimension < 3.0) {
                    return Err(c.err(&f("fractal_dimension"), fractal_dimension, "(2, 3)"));
                }
                c.positive(&f("rms_height"), *rms_height)?;
                c.positive(&f("aperture"), *aperture)?;
                c.positive(&f("element_size"), *element_size)?;
                if *aperture >= d.size[1] {
                    return Err(c.err(
                        &f("aperture"),
                        aperture,
                        &format!("< domain.size[1] = {}", d.size[1]),
                    ));
                }
                if largest_diameter > 0.0 && largest_diameter / aperture >= 1.0 {
                    return Err(c.err(
                        &f("aperture"),
                        aperture,
                        &format!("> the largest particle diameter {largest_diameter} (d/a < 1)"),
                    ));
                }
                if let Some(fl) = &scene.fluid {
                    let ratio = element_size / fl.cell_size;
                    if (ratio - ratio.round()).abs() > 1e-9 || ratio.round() < 1.0 {
                        return Err(c.err(
                            &f("element_size"),
                            element_size,
                            &format!("a whole multiple of fluid.cell_size = {}", fl.cell_size),
                        ));
                    }
                } else {
                    // without a grid the surface is sampled at the element size: the
                    // spectral generator needs an even number >= 8 of samples along x and z
                    for a in [0, 2] {
                        let n = d.size[a] / element_size;
                        let whole = (n - n.round()).abs() <= 1e-9 * n.max(1.0);
                        if !(whole && n.round() >= 8.0 && (n.round() as u64).is_multiple_of(2)) {
                            return Err(c.err(
                                &f("element_size"),
                                element_size,
                                &format!(
                                    "a size dividing domain.size[{a}] = {} into an even number >= 8 of elements (the surface is sampled at the element size without [fluid])",
                                    d.size[a]
                                ),
                            ));
                        }
                    }
                }
            }
            Wall::Stl {
                path,
                material,
                scale,
                translation,
                velocity,
            } => {
                material_known(c, names, &f("material"), material)?;
                if path.is_empty() {
                    return Err(c.err(&f("path"), "\"\"", "a path to a readable STL file"));
                }
                c.positive(&f("scale"), *scale)?;
                c.finite3(&f("translation"), *translation)?;
                c.finite3(&f("velocity"), *velocity)?;
            }
        }
    }

    Ok(())
}

/// `[coupling]`, and the resolved coupling's cells per diameter.
fn validate_coupling(c: &Checker, scene: &Scene, smallest_diameter: f64) -> Result<()> {
    match &scene.coupling {
        Coupling::None => {}
        Coupling::Unresolved { interval, .. } | Coupling::Resolved { interval, .. } => {
            if scene.fluid.is_none() {
                return Err(c.err(
                    "coupling.type",
                    "coupled",
                    "\"none\" unless a [fluid] section is given",
                ));
            }
            if scene.particles.is_empty() {
                return Err(c.err(
                    "coupling.type",
                    "coupled",
                    "\"none\" unless [[particles]] are given",
                ));
            }
            if *interval == 0 {
                return Err(c.err(
                    "coupling.interval",
                    interval,
                    "an integer >= 1 (DEM steps per CFD step)",
                ));
            }
        }
    }
    if let (Coupling::Resolved { .. }, Some(fl)) = (&scene.coupling, &scene.fluid) {
        if smallest_diameter / fl.cell_size < 8.0 {
            return Err(c.err(
                "fluid.cell_size",
                fl.cell_size,
                &format!(
                    "<= d/8 = {} for resolved coupling (>= 8 cells per diameter, seed 4.3.4)",
                    smallest_diameter / 8.0
                ),
            ));
        }
    }

    Ok(())
}

/// `[time]` and `[output]`.
fn validate_time_and_output(c: &Checker, scene: &Scene) -> Result<()> {
    let t = &scene.time;
    c.positive("time.end", t.end)?;
    if let TimeStep::Fixed(dt) = t.dem_dt {
        c.positive("time.dem_dt", dt)?;
    }
    if let TimeStep::Fixed(dt) = t.cfd_dt {
        c.positive("time.cfd_dt", dt)?;
    }
    if !(t.cfl > 0.0 && t.cfl <= 1.0) {
        return Err(c.err("time.cfl", t.cfl, "(0, 1] (eq 3.9)"));
    }
    if !(t.rayleigh_fraction > 0.0 && t.rayleigh_fraction <= 1.0) {
        return Err(c.err("time.rayleigh_fraction", t.rayleigh_fraction, "(0, 1]"));
    }
    if !(t.hertz_fraction > 0.0 && t.hertz_fraction <= 1.0) {
        return Err(c.err("time.hertz_fraction", t.hertz_fraction, "(0, 1]"));
    }
    if scene.output.every == 0 {
        return Err(c.err("output.every", 0, "an integer >= 1"));
    }
    Ok(())
}

/// The `[dem]` section: the stiffnesses belong to the linear spring-dashpot only, which
/// needs its normal stiffness.
fn validate_dem(c: &Checker, dem: &Dem) -> Result<()> {
    match dem.contact_model {
        ContactModelName::HertzMindlin => {
            for (field, v) in [
                ("dem.normal_stiffness", dem.normal_stiffness),
                ("dem.tangential_stiffness", dem.tangential_stiffness),
            ] {
                if let Some(v) = v {
                    return Err(c.err(
                        field,
                        v,
                        "not set with contact_model = \"hertz-mindlin\" (its stiffness comes \
                         from the materials); set contact_model = \"linear-spring-dashpot\"",
                    ));
                }
            }
        }
        ContactModelName::LinearSpringDashpot => {
            let Some(kn) = dem.normal_stiffness else {
                return Err(c.err(
                    "dem.normal_stiffness",
                    "missing",
                    "a finite value > 0 [N/m] (required by contact_model = \"linear-spring-dashpot\")",
                ));
            };
            c.positive("dem.normal_stiffness", kn)?;
            if let Some(kt) = dem.tangential_stiffness {
                c.positive("dem.tangential_stiffness", kt)?;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use crate::scene::Scene;

    const PACKED: &str = r#"
[domain]
size = [6e-3, 6e-3, 6e-3]
[[materials]]
name = "sand"
density = 2600.0
youngs_modulus = 5e6
poisson_ratio = 0.3
restitution = 0.5
friction = 0.6
[[particles]]
material = "sand"
diameter_range = [4e-4, 6e-4]
placement = "random-dense"
volume_fraction = 0.55
[time]
end = 1e-3
"#;

    #[test]
    fn random_dense_fraction_is_checked_against_its_own_limit() {
        let s = Scene::from_toml_str(PACKED, "p.toml").unwrap();
        let sim = crate::scene::build(&s, std::path::Path::new("p.toml")).unwrap();
        let n = sim.dem().unwrap().particles().len();
        // 0.55 of (6 mm)^3 in spheres of mean volume pi/6 E[d^3], E[d^3] = 1.3e-10 m^3
        let expected = (0.55 * 216e-9 / (std::f64::consts::PI / 6.0 * 1.3e-10)).round() as usize;
        assert_eq!(n, expected);
        let too_dense = PACKED.replace("volume_fraction = 0.55", "volume_fraction = 0.6");
        let e = Scene::from_toml_str(&too_dense, "p.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("particles[0].volume_fraction")
                && e.contains("0.6")
                && e.contains("(0, 0.58]")
                && e.contains("random-dense"),
            "{e}"
        );
    }
}
