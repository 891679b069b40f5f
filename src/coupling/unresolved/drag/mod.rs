//! Suspension drag laws: the drag on a particle among others at void fraction alpha_f
//! (seed section 3.1.3, eqs 3.10-3.16), as CFDEMcoupling-PUBLIC codes them. Each law gives
//! a coefficient `K` [kg/s] such that the Model-A drag on the particle is `K (u - v)`;
//! Model B uses `K / alpha_f` (eq 3.21). Re_p = d alpha_f |u - v| rho_f / mu (CFDEM's form:
//! the superficial slip).
//!
//! One file per law, each a unit struct implementing [`SuspensionDrag`]; the one list of
//! all laws is the `suspension_drag_laws!` invocation below, which makes the
//! [`SuspensionDragLaw`] enum a scene names (`coupling.drag`), [`SuspensionDragLaw::ALL`]
//! for everything that enumerates the laws, and the `match` the coupling's particle loop
//! dispatches through (static, no virtual call).
//!
//! To add a law: copy `koch_hill.rs` to a new file, implement [`SuspensionDrag`] from the
//! law's published equations (cite them), declare the module below and add one line
//! `Variant => file::Struct,` to the list. Its scene name is its [`SuspensionDrag::NAME`].

pub mod beetstra;
pub mod di_felice;
pub mod koch_hill;

pub use beetstra::{beetstra_f, Beetstra};
pub use di_felice::{difelice_chi, DiFelice, DIFELICE_MIN_VOID_FRACTION};
pub use koch_hill::{kochhill_f, kochhill_f0, kochhill_f3, KochHill, KOCHHILL_MIN_VOID_FRACTION};

use crate::coupling::named::{serde_by_name, ByName};

/// A suspension drag law: the drag coefficient `K` [kg/s] of a sphere among others.
pub trait SuspensionDrag {
    /// Name in scenes (`coupling.drag`), reports and benchmark case labels.
    const NAME: &'static str;
    /// The law's lower clamp of alpha_f (CFDEM's); Model B divides by the clamped alpha_f.
    const MIN_VOID_FRACTION: f64;

    /// Drag coefficient `K` [kg/s] of a sphere of diameter `d` [m] with slip speed
    /// `slip_speed` = |u - v| [m/s] at void fraction `void_fraction` (clamped to
    /// [`Self::MIN_VOID_FRACTION`, 1] as CFDEM does), in a fluid of density `rho` [kg/m^3]
    /// and dynamic viscosity `mu` [Pa s].
    fn coefficient(d: f64, void_fraction: f64, slip_speed: f64, rho: f64, mu: f64) -> f64;
}

/// Makes [`SuspensionDragLaw`] from the list of laws: one variant per law, the list, the
/// names and the static dispatch of every [`SuspensionDrag`] item.
macro_rules! suspension_drag_laws {
    ($($(#[$doc:meta])* $variant:ident => $law:ty,)+) => {
        /// A suspension drag law for a particle among others at void fraction alpha_f
        /// (one variant per law of the list in `coupling/unresolved/drag/mod.rs`).
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum SuspensionDragLaw {
            $($(#[$doc])* $variant,)+
        }

        impl SuspensionDragLaw {
            /// Every law, in list order (scene parser, `proppant check`, sweeps).
            pub const ALL: &'static [SuspensionDragLaw] = &[$(SuspensionDragLaw::$variant,)+];

            /// Short name used in scenes and benchmark case labels.
            pub fn label(&self) -> &'static str {
                match self {
                    $(SuspensionDragLaw::$variant => <$law as SuspensionDrag>::NAME,)+
                }
            }

            /// The law's lower clamp of alpha_f.
            pub fn min_void_fraction(&self) -> f64 {
                match self {
                    $(SuspensionDragLaw::$variant => <$law as SuspensionDrag>::MIN_VOID_FRACTION,)+
                }
            }

            /// Drag coefficient `K` [kg/s], see [`SuspensionDrag::coefficient`].
            #[inline]
            pub fn coefficient(
                &self,
                d: f64,
                void_fraction: f64,
                slip_speed: f64,
                rho: f64,
                mu: f64,
            ) -> f64 {
                match self {
                    $(SuspensionDragLaw::$variant => {
                        <$law as SuspensionDrag>::coefficient(d, void_fraction, slip_speed, rho, mu)
                    })+
                }
            }
        }

        impl ByName for SuspensionDragLaw {
            const NAMES: &'static [&'static str] = &[$(<$law as SuspensionDrag>::NAME,)+];

            fn name(&self) -> &'static str {
                self.label()
            }

            fn from_name(name: &str) -> Option<Self> {
                SuspensionDragLaw::ALL.iter().copied().find(|law| law.label() == name)
            }
        }
    };
}

suspension_drag_laws! {
    /// Di Felice (1994), eqs 3.10-3.11 with C_D of Dalla Valle (eq 1.3).
    DiFelice => di_felice::DiFelice,
    /// Koch & Hill (2001) as in CFDEM (eqs 3.12-3.16 with the 1/2 on F3).
    KochHill => koch_hill::KochHill,
    /// Beetstra, van der Hoef & Kuipers (2007) as in CFDEMcoupling-PFM / MFIX.
    Beetstra => beetstra::Beetstra,
}

serde_by_name!(SuspensionDragLaw);

/// Dalla Valle drag coefficient, eq 1.3: C_D = (0.63 + 4.8 / sqrt(Re_p))^2.
/// (Private to the tests; the correlations module owns the public one.)
#[cfg(test)]
fn dalla_valle_cd(re: f64) -> f64 {
    (0.63 + 4.8 / re.sqrt()).powi(2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn table(text: &str) -> Vec<Vec<f64>> {
        text.lines()
            .filter(|l| !l.starts_with('#'))
            .skip(1)
            .map(|l| l.split(',').map(|v| v.trim().parse().unwrap()).collect())
            .collect()
    }

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs()
    }

    #[test]
    fn difelice_chi_matches_the_reference_table() {
        let rows = table(include_str!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/reference-data/difelice_chi_computed.csv"
        )));
        assert!(rows.len() >= 10);
        for r in rows {
            let chi = difelice_chi(r[0]);
            assert!(
                close(chi, r[1], 2e-5),
                "Re {} chi {} vs {}",
                r[0],
                chi,
                r[1]
            );
            assert!(close(0.6f64.powf(-chi), r[2], 2e-5), "Re {}", r[0]);
        }
    }

    #[test]
    fn kochhill_and_beetstra_match_the_reference_table() {
        let rows = table(include_str!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/reference-data/kochhill_beetstra_F_computed.csv"
        )));
        assert!(rows.len() >= 9);
        for r in rows {
            let phi = r[0];
            assert!(close(kochhill_f0(phi), r[2], 2e-5), "F0 phi {phi}");
            assert!(close(kochhill_f3(phi), r[3], 2e-5), "F3 phi {phi}");
            for (col, re) in [(4, 0.0), (5, 10.0), (6, 100.0)] {
                assert!(
                    close(kochhill_f(phi, re), r[col], 2e-5),
                    "F phi {phi} Re {re}"
                );
            }
            for (col, re) in [(9, 1.0), (10, 10.0), (11, 100.0)] {
                let f = beetstra_f(phi, re);
                assert!(
                    close(f, r[col], 2e-5),
                    "Beetstra phi {phi} Re {re}: {f} vs {}",
                    r[col]
                );
            }
        }
    }

    #[test]
    fn isolated_sphere_limits() {
        let (d, rho, mu) = (5e-4, 1000.0, 3e-3);
        let slip = 0.04;
        let re = rho * d * slip / mu;
        // Di Felice at alpha_f = 1: the isolated-sphere drag (pi/8) C_D rho d^2 |s| s (eq 1.4)
        let k = SuspensionDragLaw::DiFelice.coefficient(d, 1.0, slip, rho, mu);
        let expect = PI / 8.0 * dalla_valle_cd(re) * rho * d * d * slip;
        assert!(close(k, expect, 1e-12), "{k} vs {expect}");
        // Koch-Hill and Beetstra at zero slip and alpha_f = 1: Stokes 3 pi mu d
        for law in [SuspensionDragLaw::KochHill, SuspensionDragLaw::Beetstra] {
            let k = law.coefficient(d, 1.0, 0.0, rho, mu);
            assert!(close(k, 3.0 * PI * mu * d, 1e-12), "{law:?} {k}");
        }
        // Di Felice at zero slip is finite and positive (Re_p -> 0 limit of C_D |s|)
        let k0 = SuspensionDragLaw::DiFelice.coefficient(d, 1.0, 0.0, rho, mu);
        assert!(close(
            k0,
            0.125 * 4.8f64.powi(2) * mu / d * PI * d * d,
            1e-12
        ));
    }

    #[test]
    fn void_fraction_clamps_as_cfdem() {
        let (d, rho, mu, s) = (5e-4, 1000.0, 3e-3, 0.01);
        let a = SuspensionDragLaw::DiFelice.coefficient(d, 0.1, s, rho, mu);
        let b = SuspensionDragLaw::DiFelice.coefficient(d, 0.3, s, rho, mu);
        assert_eq!(a, b);
        let a = SuspensionDragLaw::KochHill.coefficient(d, 0.2, s, rho, mu);
        let b = SuspensionDragLaw::KochHill.coefficient(d, 0.4, s, rho, mu);
        assert_eq!(a, b);
        let denser = SuspensionDragLaw::DiFelice.coefficient(d, 0.6, s, rho, mu);
        assert!(denser > SuspensionDragLaw::DiFelice.coefficient(d, 0.9, s, rho, mu));
    }
}
