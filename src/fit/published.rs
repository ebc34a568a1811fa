//! Published correlations the fitted laws are compared with (`settle fit --compare`), each with
//! its source. Newtonian drag curves:
//!
//! $$ C_d^{SN} = \frac{24}{\mathrm{Re}}\left(1 + 0.15\,\mathrm{Re}^{0.687}\right), \qquad
//!    C_d^{D} = \left(0.632 + \frac{4.8}{\sqrt{\mathrm{Re}}}\right)^2, $$
//!
//! Clift–Grace–Weber's piecewise curve; for yield-stress fluids the Ansley–Smith plasticity
//! Reynolds number $Q = \mathrm{Re}/(1 + \tfrac{7\pi}{24}\mathrm{Bi})$ in the Newtonian curve
//! (Darby), the additive-stress law $C_d = 24/\mathrm{Re}^*$ (Atapattu et al.), and Beris et
//! al.'s critical yield number as the arrest criterion.

use super::drag_law::DragLaw;
use super::fluid::Groups;
use std::f64::consts::PI;

/// Schiller & Naumann (1933), Z. Ver. Dtsch. Ing. 77, 318:
/// $C_d = (24/\mathrm{Re})(1 + 0.15\,\mathrm{Re}^{0.687})$, for Re < 800 (VALIDATION.md §3).
pub fn schiller_naumann(re: f64) -> f64 {
    24.0 / re * (1.0 + 0.15 * re.powf(0.687))
}

/// Clift, Grace & Weber (1978), *Bubbles, Drops, and Particles*, Academic Press, Table 5.2,
/// with $w = \log_{10}\mathrm{Re}$: $3/16 + 24/\mathrm{Re}$ for Re ≤ 0.01;
/// $(24/\mathrm{Re})(1 + 0.1315\,\mathrm{Re}^{0.82 - 0.05w})$ to 20;
/// $(24/\mathrm{Re})(1 + 0.1935\,\mathrm{Re}^{0.6305})$ to 260;
/// $\log_{10} C_d = 1.6435 - 1.1242w + 0.1558w^2$ to 1500 (and beyond, extrapolated).
pub fn clift_grace_weber(re: f64) -> f64 {
    let w = re.log10();
    if re <= 0.01 {
        3.0 / 16.0 + 24.0 / re
    } else if re <= 20.0 {
        24.0 / re * (1.0 + 0.1315 * re.powf(0.82 - 0.05 * w))
    } else if re <= 260.0 {
        24.0 / re * (1.0 + 0.1935 * re.powf(0.6305))
    } else {
        10f64.powf(1.6435 - 1.1242 * w + 0.1558 * w * w)
    }
}

/// Dallavalle (1948), *Micromeritics*, 2nd ed., Pitman: $C_d = (0.632 + 4.8/\sqrt{\mathrm{Re}})^2$,
/// the Newtonian curve Darby (2001, *Chemical Engineering Fluid Mechanics*, 2nd ed., Marcel
/// Dekker, ch. 11) settles spheres with.
pub fn dallavalle(re: f64) -> f64 {
    (0.632 + 4.8 / re.sqrt()).powi(2)
}

/// Ansley & Smith (1967), AIChE J. 13, 1193: the plasticity Reynolds number
/// $Q = \mathrm{Re}^2/(\mathrm{Re} + \tfrac{7\pi}{24}\mathrm{He})$ with the Hedstrom number
/// $\mathrm{He} = \mathrm{Re}\,\mathrm{Bi}$, i.e. $Q = \mathrm{Re}/(1 + \tfrac{7\pi}{24}\mathrm{Bi})$,
/// from their slip-line field around the sphere; the Newtonian curve in $Q$ is the Bingham drag.
/// With the power-law Re and the Herschel–Bulkley Bi at $U/d$ it is the generalised Q.
pub fn ansley_smith_q(re: f64, bi: f64) -> f64 {
    re / (1.0 + 7.0 * PI / 24.0 * bi)
}

/// Atapattu, Chhabra & Uhlherr (1995), J. Non-Newton. Fluid Mech. 59, 245: creeping spheres in
/// Herschel–Bulkley fluids follow $C_d = 24/\mathrm{Re}^*$, the drag of the yield stress and the
/// power-law stress added, $F = 3\pi d^2(\tau_y + K(U/d)^n)$.
pub fn atapattu(re_star: f64) -> f64 {
    24.0 / re_star
}

/// Beris, Tsamopoulos, Armstrong & Brown (1985), J. Fluid Mech. 158, 219: a sphere in a Bingham
/// fluid settles only if $Y_g = 3Y < 0.143$, i.e. $Y < 0.0477$ (VALIDATION.md §4).
pub const BERIS_CRITICAL_YIELD_NUMBER: f64 = 0.143 / 3.0;

/// Whether Beris et al.'s criterion holds a sphere of yield number `y`.
pub fn beris_arrests(y: f64) -> bool {
    y >= BERIS_CRITICAL_YIELD_NUMBER
}

/// A published drag curve as a drag law without parameters.
#[derive(Debug, Clone, Copy)]
pub struct Correlation {
    /// Short name, as in the report's table.
    pub name: &'static str,
    /// The formula, in the report's notation.
    pub formula: &'static str,
    /// The source.
    pub source: &'static str,
    /// Whether it holds for Newtonian fluids only (compared on the Newtonian rows).
    pub newtonian_only: bool,
    law: fn(&Groups) -> f64,
}

impl DragLaw for Correlation {
    fn drag_coefficient(&self, groups: &Groups, _theta: &[f64]) -> f64 {
        (self.law)(groups)
    }
}

/// The published drag curves, in the report's order.
pub fn correlations() -> [Correlation; 4] {
    [
        Correlation {
            name: "schiller-naumann",
            formula: "Cd = 24/Re (1 + 0.15 Re^0.687)",
            source: "Schiller & Naumann 1933",
            newtonian_only: true,
            law: |g| schiller_naumann(g.re),
        },
        Correlation {
            name: "clift-grace-weber",
            formula: "Cd = CGW(Re), piecewise (Clift, Grace & Weber 1978, Table 5.2)",
            source: "Clift, Grace & Weber 1978",
            newtonian_only: true,
            law: |g| clift_grace_weber(g.re),
        },
        Correlation {
            name: "darby-ansley-smith",
            formula: "Cd = (0.632 + 4.8/sqrt(Q))^2, Q = Re_PL/(1 + 7 pi Bi/24)",
            source: "Ansley & Smith 1967; Darby 2001",
            newtonian_only: false,
            law: |g| dallavalle(ansley_smith_q(g.re, g.bi)),
        },
        Correlation {
            name: "atapattu",
            formula: "Cd = 24/Re*",
            source: "Atapattu, Chhabra & Uhlherr 1995",
            newtonian_only: false,
            law: |g| atapattu(g.re_star),
        },
    ]
}

/// Looks a published correlation up by name.
pub fn correlation(name: &str) -> Option<Correlation> {
    correlations().into_iter().find(|c| c.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(value: f64, published: f64, tolerance: f64) -> bool {
        (value / published - 1.0).abs() < tolerance
    }

    #[test]
    fn schiller_naumann_gives_1_092_at_re_100() {
        assert!(
            close(schiller_naumann(100.0), 1.092, 1e-3),
            "{}",
            schiller_naumann(100.0)
        );
    }

    /// VALIDATION.md §3's table of Clift–Grace–Weber values, to 0.1 %.
    #[test]
    fn clift_grace_weber_matches_its_table() {
        for (re, cd) in [
            (1.0, 27.16),
            (10.0, 4.258),
            (20.0, 2.715),
            (50.0, 1.574),
            (100.0, 1.087),
            (200.0, 0.776),
        ] {
            let value = clift_grace_weber(re);
            assert!(close(value, cd, 1e-3), "Re {re}: {value} against {cd}");
        }
    }

    #[test]
    fn the_curves_tend_to_stokes_drag_in_creeping_flow() {
        // Within 0.1 % of 24/Re at Re = 1e-6 (CGW: 3/16 + 24/Re; SN: 0.15 Re^0.687).
        let re = 1e-6;
        assert!(close(clift_grace_weber(re), 24.0 / re, 1e-3));
        assert!(close(schiller_naumann(re), 24.0 / re, 1e-3));
        // Dallavalle's creeping limit is 23.04/Re, 4 % below Stokes, as published.
        assert!(close(dallavalle(re), 23.04 / re, 2e-3));
    }

    #[test]
    fn ansley_smith_reduces_to_re_without_a_yield_stress_and_adds_seven_pi_over_24_bi() {
        assert_eq!(ansley_smith_q(3.0, 0.0), 3.0);
        // Q = Re²/(Re + 7π He/24) with He = Re Bi.
        let (re, bi) = (2.0, 5.0);
        let he = re * bi;
        assert!(close(
            ansley_smith_q(re, bi),
            re * re / (re + 7.0 * PI * he / 24.0),
            1e-14
        ));
    }

    #[test]
    fn atapattu_is_twenty_four_over_re_star() {
        assert_eq!(atapattu(0.5), 48.0);
    }

    #[test]
    fn beris_critical_yield_number_is_0_0477() {
        assert!(close(BERIS_CRITICAL_YIELD_NUMBER, 0.0477, 1e-3));
        assert!(!beris_arrests(0.047) && beris_arrests(0.048));
    }
}
