//! Random and mutated TOML never makes the scene parser panic: it returns a
//! scene or an error (issue: bad input is an error, never a panic).

use proppant::scene::Scene;
use proptest::prelude::*;

const BASE: &str = include_str!("fixtures/fuzz_base.toml");

#[test]
fn base_scene_is_valid() {
    Scene::from_toml_str(BASE, "base.toml").unwrap();
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn random_text_never_panics(text in "\\PC{0,400}") {
        let _ = Scene::from_toml_str(&text, "random.toml");
    }

    #[test]
    fn mutated_scene_never_panics(pos in 0usize..BASE.len(), len in 0usize..12, insert in "[ -~]{0,12}") {
        let mut bytes: Vec<u8> = BASE.as_bytes().to_vec();
        let end = (pos + len).min(bytes.len());
        bytes.splice(pos..end, insert.bytes());
        let text = String::from_utf8_lossy(&bytes).into_owned();
        let _ = Scene::from_toml_str(&text, "mutated.toml");
    }

    #[test]
    fn numbers_replaced_by_extremes_never_panic(which in 0usize..60, value in prop_oneof![
        Just("0.0".to_string()), Just("-1.0".to_string()), Just("1e308".to_string()), Just("-1e-300".to_string()),
        Just("nan".to_string()), Just("inf".to_string()), Just("-inf".to_string()), Just("\"x\"".to_string()), Just("[]".to_string())
    ]) {
        // Replace the which-th numeric literal of the base scene.
        let mut count = 0;
        let mut out = String::new();
        for line in BASE.lines() {
            if let Some((key, rhs)) = line.split_once(" = ") {
                if rhs.chars().next().is_some_and(|c| c.is_ascii_digit()) {
                    if count == which {
                        out.push_str(&format!("{key} = {value}\n"));
                        count += 1;
                        continue;
                    }
                    count += 1;
                }
            }
            out.push_str(line);
            out.push('\n');
        }
        let _ = Scene::from_toml_str(&out, "extreme.toml");
    }
}

const STL_SCENE: &str = include_str!("fixtures/stl_wall_drop.toml");

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Random or damaged STL bytes (ASCII-looking or binary-sized) give an STL wall or a
    /// refusal from the builder, never a panic.
    #[test]
    fn random_stl_files_never_panic(
        kind in 0usize..3,
        bytes in proptest::collection::vec(any::<u8>(), 0..400),
        words in proptest::collection::vec(prop_oneof![
            Just("solid".to_string()), Just("facet".to_string()), Just("outer".to_string()),
            Just("loop".to_string()), Just("vertex".to_string()), Just("endloop".to_string()),
            Just("1e-3".to_string()), Just("0".to_string()), Just("nan".to_string()),
            Just("-4e-3".to_string()), Just("1e400".to_string())
        ], 0..60),
    ) {
        let data: Vec<u8> = match kind {
            0 => bytes,
            1 => format!("solid x {}", words.join(" ")).into_bytes(),
            _ => {
                // binary-sized: 80-byte header, count, 50 bytes per triangle
                let n = bytes.len() / 50;
                let mut b = vec![0u8; 80];
                b.extend_from_slice(&(n as u32).to_le_bytes());
                b.extend_from_slice(&bytes[..50 * n]);
                b
            }
        };
        let dir = std::env::temp_dir().join(format!("proppant-fuzz-stl-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("wall.stl"), &data).unwrap();
        let scene = Scene::from_toml_str(STL_SCENE, "stl.toml").unwrap();
        let _ = proppant::scene::build(&scene, &dir.join("stl.toml"));
    }
}
