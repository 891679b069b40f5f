//! A damaged checkpoint is refused with a message naming the file and what is wrong, never
//! a panic: property tests that flip or cut random bytes of real checkpoints (a DEM run with
//! contacts in progress and an unresolved CFD-DEM run), and a test that tampers with the
//! state and re-seals the checksums, so the decoders' own checks are exercised too.

use proppant::io::checkpoint::{self, Encoder, HEADER_BYTES, MAGIC, VERSION};
use proppant::scene::{build, Scene, Simulation};
use proptest::prelude::*;
use std::path::Path;
use std::sync::OnceLock;

/// Checkpoint bytes of a DEM run with pair contacts in progress, and where its state
/// starts (after the stored scene and scene directory).
fn dem_checkpoint() -> &'static (Vec<u8>, usize) {
    static BYTES: OnceLock<(Vec<u8>, usize)> = OnceLock::new();
    BYTES.get_or_init(|| {
        let text = include_str!("fixtures/restart_two_materials.toml");
        let scene = Scene::from_toml_str(text, "restart.toml").unwrap();
        let mut sim = build(&scene, Path::new("restart.toml")).unwrap();
        while sim.dem().unwrap().pair_contact_count() == 0 && sim.steps() < 20_000 {
            sim.step().unwrap();
        }
        sim.run_steps(50).unwrap();
        assert!(sim.dem().unwrap().pair_contact_count() > 0);
        let bytes = sim.checkpoint().unwrap();
        let state = state_offset(&bytes);
        (bytes, state)
    })
}

/// Checkpoint bytes of the unresolved settling example after a few coupled steps.
fn coupled_checkpoint() -> &'static (Vec<u8>, usize) {
    static BYTES: OnceLock<(Vec<u8>, usize)> = OnceLock::new();
    BYTES.get_or_init(|| {
        let text = include_str!("../examples/settling_unresolved.toml");
        let scene = Scene::from_toml_str(text, "settling.toml").unwrap();
        let mut sim = build(&scene, Path::new("settling.toml")).unwrap();
        sim.run_steps(3).unwrap();
        assert!(sim.fluid().is_some() && sim.dem().is_some());
        let bytes = sim.checkpoint().unwrap();
        let state = state_offset(&bytes);
        (bytes, state)
    })
}

/// The byte where the DEM/fluid state starts: after the header and two length-prefixed
/// strings (the scene's TOML and its directory), as `Simulation::checkpoint` writes them.
fn state_offset(bytes: &[u8]) -> usize {
    let mut at = HEADER_BYTES;
    for _ in 0..2 {
        let n = u64::from_le_bytes(bytes[at..at + 8].try_into().unwrap()) as usize;
        at += 8 + n;
    }
    at
}

/// `bytes` with the checksums and the payload length recomputed (as a writer would).
fn resealed(bytes: &[u8]) -> Vec<u8> {
    let mut e = Encoder::new();
    e.bytes = bytes[..bytes.len() - 4].to_vec();
    checkpoint::finish(e)
}

fn restore_message(bytes: &[u8], source: &str) -> String {
    match Simulation::restore(bytes, source) {
        Ok(_) => panic!("{source}: a damaged checkpoint was accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn the_real_checkpoints_restore() {
    for (bytes, _) in [dem_checkpoint(), coupled_checkpoint()] {
        let sim = Simulation::restore(bytes, "whole.bin").unwrap();
        // and they are this build's format
        assert_eq!(&bytes[..MAGIC.len()], MAGIC);
        assert_eq!(
            u32::from_le_bytes(bytes[MAGIC.len()..MAGIC.len() + 4].try_into().unwrap()),
            VERSION
        );
        assert_eq!(sim.checkpoint().unwrap(), *bytes);
    }
}

#[test]
fn an_older_format_is_refused_by_its_version() {
    let (bytes, _) = dem_checkpoint();
    let mut old = bytes.clone();
    old[MAGIC.len()..MAGIC.len() + 4].copy_from_slice(&5u32.to_le_bytes());
    let message = restore_message(&old, "old.bin");
    assert!(
        message.contains("old.bin")
            && message.contains("format version 5")
            && message.contains("older"),
        "{message}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    /// Any file cut short is refused as truncated at the byte where it ends.
    #[test]
    fn a_truncated_checkpoint_is_refused(which in 0usize..2, fraction in 0.0f64..1.0) {
        let (bytes, _) = if which == 0 { dem_checkpoint() } else { coupled_checkpoint() };
        let cut = ((bytes.len() as f64) * fraction) as usize;
        let message = restore_message(&bytes[..cut], "cut.bin");
        prop_assert!(message.contains("cut.bin"), "{}", message);
        prop_assert!(message.contains(&format!("truncated at byte {cut}")), "{}", message);
        if cut >= HEADER_BYTES {
            prop_assert!(message.contains(&format!("of {}", bytes.len())), "{}", message);
        }
    }

    /// Random bytes changed anywhere: refused (magic, version, header or whole-file
    /// checksum), naming the file.
    #[test]
    fn a_flipped_checkpoint_is_refused(
        which in 0usize..2,
        flips in prop::collection::vec((0.0f64..1.0, 1u8..=255), 1..8),
    ) {
        let (bytes, _) = if which == 0 { dem_checkpoint() } else { coupled_checkpoint() };
        let mut damaged = bytes.clone();
        for (at, xor) in &flips {
            let i = ((bytes.len() as f64) * at) as usize;
            damaged[i] ^= xor;
        }
        prop_assume!(damaged != *bytes); // two flips of one byte may cancel
        let message = restore_message(&damaged, "flipped.bin");
        prop_assert!(message.contains("flipped.bin"), "{}", message);
        prop_assert!(
            ["checksum mismatch", "wrong magic", "format version"]
                .iter()
                .any(|w| message.contains(w)),
            "{}",
            message
        );
    }

    /// Changed state behind valid checksums (what no damage produces by chance, but a
    /// writer bug could): the decoders either refuse it or restore something; never a panic.
    #[test]
    fn tampered_state_behind_valid_checksums_never_panics(
        which in 0usize..2,
        flips in prop::collection::vec((0.0f64..1.0, 1u8..=255), 1..6),
        cut in prop::option::of(0.0f64..1.0),
    ) {
        let (bytes, state) = if which == 0 { dem_checkpoint() } else { coupled_checkpoint() };
        let (bytes, state) = (bytes.as_slice(), *state);
        let body = bytes.len() - 4;
        let mut damaged = bytes[..body].to_vec();
        for (at, xor) in &flips {
            let i = state + (((body - state) as f64) * at) as usize;
            damaged[i] ^= xor;
        }
        if let Some(c) = cut {
            damaged.truncate(state + (((body - state) as f64) * c) as usize);
        }
        damaged.extend_from_slice(&[0; 4]);
        let _ = Simulation::restore(&resealed(&damaged), "tampered.bin");
    }
}
