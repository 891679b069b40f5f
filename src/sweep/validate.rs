//! Checks of a sweep file (parameter paths, names, list lengths, replicas) and of every
//! expanded case (the scene parser, `scene::validate` and `scene::check`), all before any
//! case is written or run. Every refusal names the sweep file, the case, the field, the value
//! and the allowed range.

use super::layout::CheckValues;
use super::path::{self, FieldPath};
use super::{Combine, Derive, Parameter, Replica, SweepFile, MAX_CASES};
use crate::scene::{self, Scene};
use crate::{Error, Result};
use std::path::Path;

/// Column names `cases.csv` uses itself (parameter names may not take them).
pub(crate) const RESERVED: [&str; 6] = ["index", "case", "replica", "status", "wall_s", "error"];
/// Prefixes of `cases.csv`'s own columns.
pub(crate) const RESERVED_PREFIXES: [&str; 2] = ["check_", "final_"];
/// Other fixed columns.
pub(crate) const RESERVED_MORE: [&str; 1] = ["restarted_from"];

/// A sweep file after its checks.
pub(crate) struct Checked {
    /// The base scene with `[set]` applied.
    pub(crate) tree: toml::Value,
    pub(crate) parameters: Vec<Parameter>,
    /// Per axis of the grid: the parameters it moves together and its length.
    pub(crate) axes: Vec<(Vec<usize>, usize)>,
    /// One entry per replica (`[None]` without replicas).
    pub(crate) replicas: Vec<Option<Replica>>,
    /// Number of cases.
    pub(crate) total: usize,
}

/// Check the sweep file against its base scene.
pub(crate) fn check_sweep_file(
    spec: &SweepFile,
    base: &toml::Value,
    label: &str,
) -> Result<Checked> {
    let mut tree = base.clone();
    let mut set = Vec::new();
    flatten("", &spec.set, &mut set);
    for (key, value) in &set {
        let field = format!("{label}: set.{key:?}");
        let p = FieldPath::parse(key, &field)?;
        p.set(&mut tree, value.clone(), &field)?;
    }
    let mut parameters: Vec<Parameter> = Vec::with_capacity(spec.parameters.len());
    let mut taken: Vec<String> = Vec::new();
    for (i, ps) in spec.parameters.iter().enumerate() {
        let field = |what: &str| format!("{label}: parameters[{i}].{what}");
        let path = FieldPath::parse(&ps.path, &field("path"))?;
        if ps.values.is_empty() {
            return Err(Error::invalid(
                field("values"),
                "[]",
                "a list of at least one value",
            ));
        }
        let name = ps.name.clone().unwrap_or_else(|| ps.path.clone());
        let mut names = vec![name.clone()];
        if let Some(d) = ps.derive {
            if ps.name.is_none() || name == ps.path {
                return Err(Error::invalid(
                    field("name"),
                    format!("{name:?}"),
                    "a name for the derived parameter's own value (e.g. \"Re\"), other than its path",
                ));
            }
            names.push(ps.path.clone());
            for (k, v) in ps.values.iter().enumerate() {
                let x = v.as_float().or(v.as_integer().map(|k| k as f64));
                if !x.is_some_and(|x| x.is_finite() && x > 0.0) {
                    return Err(Error::invalid(
                        format!("{}[{k}]", field("values")),
                        path::show(v),
                        format!("a finite number > 0 (the target of derive = {d:?})"),
                    ));
                }
            }
        }
        for n in &names {
            reserved_or_taken(n, &taken, &field("name"))?;
            taken.push(n.clone());
        }
        if parameters.iter().any(|p| p.path == path) {
            return Err(Error::invalid(
                field("path"),
                &ps.path,
                "a path no other parameter sets",
            ));
        }
        if set.iter().any(|(k, _)| *k == ps.path) {
            return Err(Error::invalid(
                field("path"),
                &ps.path,
                "a path [set] does not also set",
            ));
        }
        if ps.group.is_some() && spec.combine == Combine::Zip {
            return Err(Error::invalid(
                field("group"),
                format!("{:?}", ps.group.as_deref().unwrap_or("")),
                "no group with combine = \"zip\" (every parameter is zipped already)",
            ));
        }
        // the path must lead somewhere in the base scene: try the first value
        let mut trial = tree.clone();
        path.set(&mut trial, ps.values[0].clone(), &field("path"))?;
        parameters.push(Parameter {
            name,
            path,
            values: ps.values.clone(),
            derive: ps.derive,
        });
    }
    let axes = axes(spec, &parameters, label)?;
    let replicas = replicas(spec, &tree, &parameters, label)?;
    let mut total: usize = replicas.len();
    for (_, len) in &axes {
        total = total.saturating_mul(*len);
    }
    if total > MAX_CASES {
        return Err(Error::invalid(
            format!("{label}: parameters"),
            format!("a sweep of {total} cases"),
            format!("at most {MAX_CASES} cases"),
        ));
    }
    Ok(Checked {
        tree,
        parameters,
        axes,
        replicas,
        total,
    })
}

/// `[set]` as (path, value) pairs: a table is merged key by key (`[set.output] vtk = false`
/// is `"output.vtk" = false`), not put in place of the scene's table.
fn flatten(prefix: &str, table: &toml::Table, out: &mut Vec<(String, toml::Value)>) {
    for (key, value) in table {
        let path = if prefix.is_empty() {
            key.clone()
        } else {
            format!("{prefix}.{key}")
        };
        match value {
            toml::Value::Table(t) => flatten(&path, t, out),
            v => out.push((path, v.clone())),
        }
    }
}

fn reserved_or_taken(name: &str, taken: &[String], field: &str) -> Result<()> {
    if name.trim().is_empty() {
        return Err(Error::invalid(field, "\"\"", "a non-empty name"));
    }
    let reserved = RESERVED.contains(&name)
        || RESERVED_MORE.contains(&name)
        || RESERVED_PREFIXES.iter().any(|p| name.starts_with(p));
    if reserved {
        return Err(Error::invalid(
            field,
            format!("{name:?}"),
            format!(
                "a name other than cases.csv's own columns ({}, {}) and not starting with {}",
                RESERVED.join(", "),
                RESERVED_MORE.join(", "),
                RESERVED_PREFIXES.join(" or ")
            ),
        ));
    }
    if taken.iter().any(|t| t == name) {
        return Err(Error::invalid(
            field,
            format!("{name:?}"),
            "a name (or path) no other parameter has",
        ));
    }
    Ok(())
}

/// The grid's axes: every ungrouped parameter is one; a group (or, zipped, all of them) is
/// one whose members have lists of one length.
fn axes(
    spec: &SweepFile,
    parameters: &[Parameter],
    label: &str,
) -> Result<Vec<(Vec<usize>, usize)>> {
    let mut axes: Vec<(Option<String>, Vec<usize>, usize)> = Vec::new();
    for (i, (ps, p)) in spec.parameters.iter().zip(parameters).enumerate() {
        let key = match spec.combine {
            Combine::Zip => Some(String::new()),
            Combine::Grid => ps.group.clone(),
        };
        let len = p.values.len();
        match key
            .as_ref()
            .and_then(|k| axes.iter_mut().find(|a| a.0.as_ref() == Some(k)))
        {
            Some(axis) => {
                if axis.2 != len {
                    let first = axis.1[0];
                    return Err(Error::invalid(
                        format!("{label}: parameters[{i}].values"),
                        format!("a list of {len} values"),
                        format!(
                            "{} values, as parameters[{first}] ({}) it is zipped with",
                            axis.2, parameters[first].name
                        ),
                    ));
                }
                axis.1.push(i);
            }
            None => axes.push((key, vec![i], len)),
        }
    }
    Ok(axes.into_iter().map(|(_, m, len)| (m, len)).collect())
}

/// The replicas' seeds: the listed paths, or every random particle group's and rough-fracture
/// wall's `seed`, each the base scene's value plus the replica number.
fn replicas(
    spec: &SweepFile,
    tree: &toml::Value,
    parameters: &[Parameter],
    label: &str,
) -> Result<Vec<Option<Replica>>> {
    let Some(r) = &spec.replicas else {
        return Ok(vec![None]);
    };
    let count = usize::try_from(r.count).unwrap_or(usize::MAX);
    if count == 0 || count > MAX_CASES {
        return Err(Error::invalid(
            format!("{label}: replicas.count"),
            r.count,
            format!("1..={MAX_CASES}"),
        ));
    }
    let paths: Vec<FieldPath> = match &r.seeds {
        Some(list) => list
            .iter()
            .enumerate()
            .map(|(k, s)| FieldPath::parse(s, &format!("{label}: replicas.seeds[{k}]")))
            .collect::<Result<_>>()?,
        None => default_seeds(tree),
    };
    if paths.is_empty() && count > 1 {
        return Err(Error::invalid(
            format!("{label}: replicas.seeds"),
            "no seed to vary (the base scene has no random particle group or rough-fracture wall)",
            "the seed paths to vary, e.g. [\"particles[0].seed\"]",
        ));
    }
    let mut bases = Vec::with_capacity(paths.len());
    for (k, p) in paths.iter().enumerate() {
        let field = format!("{label}: replicas.seeds[{k}]");
        if parameters.iter().any(|q| q.path == *p) {
            return Err(Error::invalid(
                &field,
                p.as_str(),
                "a seed no parameter sets",
            ));
        }
        let base = match p.get(tree) {
            None => 0,
            Some(toml::Value::Integer(s)) => *s,
            Some(v) => {
                return Err(Error::invalid(
                    &field,
                    format!("{} ({})", p, path::type_name(v)),
                    "the path of an integer seed",
                ))
            }
        };
        let mut trial = tree.clone();
        p.set(&mut trial, toml::Value::Integer(base), &field)?;
        bases.push(base);
    }
    Ok((0..count as u64)
        .map(|number| {
            Some(Replica {
                number,
                seeds: paths
                    .iter()
                    .zip(&bases)
                    .map(|(p, b)| (p.clone(), b.saturating_add(number as i64)))
                    .collect(),
            })
        })
        .collect())
}

/// `particles[k].seed` of every random group and `walls[k].seed` of every rough-fracture wall.
fn default_seeds(tree: &toml::Value) -> Vec<FieldPath> {
    let mut out = Vec::new();
    let mut scan = |list: &str, key: &str, want: &str| {
        if let Some(items) = tree.get(list).and_then(|v| v.as_array()) {
            for (k, item) in items.iter().enumerate() {
                if item.get(key).and_then(|v| v.as_str()) == Some(want) {
                    if let Ok(p) = FieldPath::parse(&format!("{list}[{k}].seed"), "") {
                        out.push(p);
                    }
                }
            }
        }
    };
    scan("particles", "placement", "random");
    scan("walls", "type", "rough-fracture");
    out
}

/// Put one case's values into `tree` (the base with `[set]`): the parameters, the replica's
/// seeds, STL paths made absolute (the case's scene lives elsewhere), then the derived
/// values from the scene so far. Returns the derived values in parameter order.
pub(crate) fn apply_case(
    tree: &mut toml::Value,
    parameters: &[Parameter],
    combo: &[usize],
    replica: Option<&Replica>,
    base_dir: &Path,
    case: &str,
) -> Result<Vec<f64>> {
    for (i, (p, &k)) in parameters.iter().zip(combo).enumerate() {
        if p.derive.is_none() {
            let field = format!("{case}: parameters[{i}] ({})", p.name);
            p.path.set(tree, p.values[k].clone(), &field)?;
        }
    }
    if let Some(r) = replica {
        for (p, seed) in &r.seeds {
            p.set(
                tree,
                toml::Value::Integer(*seed),
                &format!("{case}: replicas.seeds"),
            )?;
        }
    }
    if let Some(walls) = tree.get_mut("walls").and_then(|w| w.as_array_mut()) {
        for w in walls {
            let is_stl = w.get("type").and_then(|t| t.as_str()) == Some("stl");
            if let (true, Some(t)) = (is_stl, w.as_table_mut()) {
                if let Some(toml::Value::String(p)) = t.get("path") {
                    if Path::new(p).is_relative() {
                        let full = base_dir.join(p).display().to_string();
                        t.insert("path".into(), toml::Value::String(full));
                    }
                }
            }
        }
    }
    let mut derived = Vec::new();
    if parameters.iter().any(|p| p.derive.is_some()) {
        let text = toml::to_string(&*tree).map_err(|e| Error::Io {
            path: case.to_string(),
            detail: e.to_string(),
        })?;
        let scene = Scene::from_toml_str(&text, case)?;
        for (i, (p, &k)) in parameters.iter().zip(combo).enumerate() {
            let Some(d) = p.derive else { continue };
            let target = p.values[k]
                .as_float()
                .or(p.values[k].as_integer().map(|k| k as f64))
                .unwrap_or(f64::NAN);
            let field = format!("{case}: parameters[{i}] ({} = {target})", p.name);
            let value = derive(d, target, &scene, &field)?;
            p.path.set(tree, toml::Value::Float(value), &field)?;
            derived.push(value);
        }
    }
    Ok(derived)
}

/// The value a derived parameter puts at its path.
fn derive(d: Derive, target: f64, scene: &Scene, field: &str) -> Result<f64> {
    match d {
        Derive::ChannelReynolds => {
            let Some(fl) = &scene.fluid else {
                return Err(Error::invalid(
                    field,
                    "a scene without [fluid]",
                    "derive = \"channel-reynolds\" on a scene with a fluid",
                ));
            };
            let Some(a) = scene::derived::aperture(scene) else {
                return Err(Error::invalid(
                    field,
                    "a scene without an aperture",
                    "derive = \"channel-reynolds\" on a scene with a rough fracture or two facing plane walls",
                ));
            };
            // Re_|| = 2 rho_f u a / mu (seed eq 2.7), solved for u
            Ok(target * fl.viscosity / (2.0 * fl.density * a))
        }
    }
}

/// Parse, validate and check one case's scene text: what `proppant check` would refuse is
/// refused here, naming the case.
pub(crate) fn check_case(text: &str, case: &str) -> Result<CheckValues> {
    let scene = Scene::from_toml_str(text, case).map_err(|e| name_case(e, case))?;
    let report = scene::check(&scene, case).map_err(|e| name_case(e, case))?;
    // a fixed step `proppant check` flags as one the run will refuse is refused now
    for (field, step) in [
        ("time.dem_dt", &report.dem_step),
        ("time.cfd_dt", &report.cfd_step),
    ] {
        if let Some(s) = step {
            if s.limited_by.contains("the run will refuse it") {
                return Err(Error::invalid(
                    format!("{case}: {field}"),
                    format!("{:e} s", s.dt),
                    format!("a step the run accepts: {}", s.limited_by),
                ));
            }
        }
    }
    Ok(CheckValues::from_report(&report))
}

/// An error of the scene code with the case named in it (the builder's refusals name the
/// field but not the file).
fn name_case(e: Error, case: &str) -> Error {
    if e.to_string().contains(case) {
        return e;
    }
    match e {
        Error::InvalidInput {
            field,
            value,
            allowed,
        } => Error::InvalidInput {
            field: format!("{case}: {field}"),
            value,
            allowed,
        },
        Error::Numerical { context, detail } => Error::Numerical {
            context: format!("{case}: {context}"),
            detail,
        },
        Error::Fault(m) => Error::Fault(format!("{case}: {m}")),
        Error::Io { path, detail } => Error::Io {
            path: format!("{case}: {path}"),
            detail,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_seeds_find_random_groups_and_rough_walls() {
        let tree: toml::Value = toml::from_str(
            "[[particles]]\nplacement = \"explicit\"\n[[particles]]\nplacement = \"random\"\n\
             [[walls]]\ntype = \"plane\"\n[[walls]]\ntype = \"rough-fracture\"\n",
        )
        .unwrap();
        let seeds: Vec<String> = default_seeds(&tree).iter().map(|p| p.to_string()).collect();
        assert_eq!(seeds, ["particles[1].seed", "walls[1].seed"]);
    }
}
