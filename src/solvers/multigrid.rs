//! The geometric multigrid V-cycle, generic over the operator.
//!
//! For $A x = b$ on level $\ell$: pre-smooth, form $r = b - A x$, restrict $b_{\ell+1} = R r$,
//! solve the coarse correction $A_{\ell+1} e = b_{\ell+1}$ by recursion from $e = 0$, prolong
//! $x \leftarrow x + P e$, post-smooth (optionally with the pre-smoother's passes in reverse
//! order, so that the cycle is symmetric). The coarsest level is solved by the operator itself.
//! Singular operators (constant null space: periodic or all-Neumann Poisson) have the mean
//! removed from the right-hand side before the solve and from the solution after it (the mean
//! of an iterate does not change its residual, so the cycles need not remove it).
//!
//! Convergence is judged in the max norm of the residual, which the caller states in physical
//! terms (for the pressure, as $\max|\nabla\cdot u|\,\Delta t$).

use crate::grid::{Field, Layout};

/// Padded index ranges per axis (first and last, inclusive): the part of a level's unknowns
/// an operation touches.
pub type Window = [(usize, usize); 3];

/// What the engine needs of an operator, level by level (level 0 is the finest). The
/// operations on a [`Window`] act on its unknowns only; the plain ones on all of them.
pub trait MultigridOperator: Sync {
    /// Number of levels, at least 1.
    fn levels(&self) -> usize;
    /// The layout of `level`: its cells, unknowns and periodic axes.
    fn level_layout(&self, level: usize) -> Layout;
    /// Writes $r = b - A x$ on the unknowns of `window` and returns their $\max |r|$. May
    /// refresh `x`'s ghosts.
    fn residual_within(
        &self,
        level: usize,
        window: &Window,
        x: &mut Field,
        b: &Field,
        r: &mut Field,
    ) -> f64;
    /// Applies `sweeps` smoothing sweeps to $A x = b$ on the unknowns of `window`, in `order`.
    fn smooth_within(
        &self,
        level: usize,
        window: &Window,
        x: &mut Field,
        b: &Field,
        sweeps: usize,
        order: SweepOrder,
    );
    /// Solves $A x = b$ on the coarsest level (to an accuracy well below one V-cycle's error).
    fn solve_coarsest(&self, x: &mut Field, b: &Field);
    /// Restricts the residual of `fine_level` onto the right-hand side of `fine_level + 1`, at
    /// the coarse unknowns of `coarse_window`.
    fn restrict_within(
        &self,
        fine_level: usize,
        coarse_window: &Window,
        fine: &Field,
        coarse: &mut Field,
    );
    /// Adds the prolonged correction of `fine_level + 1` to `fine` on the unknowns of
    /// `fine_window`.
    fn prolong_add_within(
        &self,
        fine_level: usize,
        fine_window: &Window,
        coarse: &Field,
        fine: &mut Field,
    );
    /// The coarse unknowns of `fine_level + 1` whose restriction reads `fine_window`.
    fn coarse_window(&self, fine_level: usize, fine_window: &Window) -> Window;
    /// The coarse unknowns of `fine_level + 1` that the prolongation onto `fine_window` reads.
    fn prolong_reach(&self, fine_level: usize, fine_window: &Window) -> Window;
    /// Whether $A$ has the constant null space.
    fn is_singular(&self) -> bool;
    /// Removes the mean over the unknowns of `level`.
    fn remove_mean(&self, level: usize, field: &mut Field);

    /// Interior cell counts of `level` (fields are padded by one ghost layer).
    fn cells(&self, level: usize) -> [usize; 3] {
        self.level_layout(level).cells
    }
    /// Writes $r = b - A x$ on the unknowns and returns $\max |r|$. May refresh `x`'s ghosts.
    fn residual(&self, level: usize, x: &mut Field, b: &Field, r: &mut Field) -> f64 {
        self.residual_within(level, &self.level_layout(level).range, x, b, r)
    }
    /// Applies `sweeps` smoothing sweeps to $A x = b$, in `order`.
    fn smooth(&self, level: usize, x: &mut Field, b: &Field, sweeps: usize, order: SweepOrder) {
        let window = self.level_layout(level).range;
        self.smooth_within(level, &window, x, b, sweeps, order);
    }
    /// Restricts the residual of `fine_level` onto the right-hand side of `fine_level + 1`.
    fn restrict(&self, fine_level: usize, fine: &Field, coarse: &mut Field) {
        let window = self.level_layout(fine_level + 1).range;
        self.restrict_within(fine_level, &window, fine, coarse);
    }
    /// Adds the prolonged correction of `fine_level + 1` to `fine`.
    fn prolong_add(&self, fine_level: usize, coarse: &Field, fine: &mut Field) {
        let window = self.level_layout(fine_level).range;
        self.prolong_add_within(fine_level, &window, coarse, fine);
    }
}

/// The order of a smoother's passes; `Reverse` (for red-black, black before red) as the
/// post-smoother makes the V-cycle a symmetric operator, as a conjugate-gradient preconditioner
/// must be.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SweepOrder {
    Forward,
    Reverse,
}

impl SweepOrder {
    /// Runs `sweeps` red-black sweeps, each a `half_sweep` of one colour (0 red, 1 black) and
    /// then the other, in this order.
    pub fn red_black(self, sweeps: usize, mut half_sweep: impl FnMut(usize)) {
        let colours = match self {
            SweepOrder::Forward => [0, 1],
            SweepOrder::Reverse => [1, 0],
        };
        for _ in 0..sweeps {
            for colour in colours {
                half_sweep(colour);
            }
        }
    }
}

/// Cycle parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MultigridSettings {
    /// Smoothing sweeps before the coarse correction.
    pub pre_sweeps: usize,
    /// Smoothing sweeps after it.
    pub post_sweeps: usize,
    /// Most V-cycles per solve before it is reported as not converged.
    pub max_cycles: usize,
    /// Whether the post-smoother reverses the pre-smoother's order, which makes the cycle a
    /// symmetric operator (needed as a CG preconditioner). Off, the red-black V(2,2)-cycle of the
    /// 64³ Poisson problem reduces the residual by 0.088 per cycle; on, by 0.150.
    pub symmetric: bool,
}

impl Default for MultigridSettings {
    fn default() -> Self {
        MultigridSettings {
            pre_sweeps: 2,
            post_sweeps: 2,
            max_cycles: 50,
            symmetric: false,
        }
    }
}

/// What one solve did.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct SolveStats {
    /// V-cycles performed.
    pub cycles: usize,
    /// $\max|b - A x_0|$.
    pub initial_residual: f64,
    /// $\max|b - A x|$ at return.
    pub final_residual: f64,
    /// Whether `final_residual <= tolerance`.
    pub converged: bool,
}

impl SolveStats {
    /// Mean residual reduction per cycle, $(r_\text{final}/r_\text{initial})^{1/\text{cycles}}$.
    pub fn convergence_factor(&self) -> f64 {
        if self.cycles == 0 || self.initial_residual == 0.0 {
            0.0
        } else {
            (self.final_residual / self.initial_residual).powf(1.0 / self.cycles as f64)
        }
    }
}

/// The V-cycle engine with its workspace, sized once for an operator's hierarchy.
#[derive(Debug, Clone)]
pub struct Multigrid {
    pub settings: MultigridSettings,
    /// Coarse-level corrections, levels 1.. (index 0 unused).
    corrections: Vec<Field>,
    /// Coarse-level right-hand sides, levels 1.. (index 0 unused).
    rhs: Vec<Field>,
    /// Residuals, all levels.
    residuals: Vec<Field>,
}

impl Multigrid {
    pub fn new(operator: &impl MultigridOperator, settings: MultigridSettings) -> Self {
        let fields: Vec<Field> = (0..operator.levels())
            .map(|level| Field::zeros(operator.cells(level)))
            .collect();
        let mut coarse = fields.clone();
        coarse[0] = Field::zeros([0; 3]);
        Multigrid {
            settings,
            corrections: coarse.clone(),
            rhs: coarse,
            residuals: fields,
        }
    }

    /// Bytes of workspace.
    pub fn bytes(&self) -> usize {
        [&self.corrections, &self.rhs, &self.residuals]
            .iter()
            .flat_map(|v| v.iter())
            .map(Field::bytes)
            .sum()
    }

    /// Solves $A x = b$ from the initial guess in `x` until $\max|b - Ax| \le$ `tolerance` or
    /// `max_cycles` V-cycles. For a singular operator the mean of `b` is removed first.
    pub fn solve<O: MultigridOperator>(
        &mut self,
        operator: &O,
        x: &mut Field,
        b: &mut Field,
        tolerance: f64,
    ) -> SolveStats {
        self.solve_within(operator, x, b, tolerance, 0.0)
    }

    /// [`Multigrid::solve`], stopping also once $\max|b - Ax|$ has fallen to `reduction` times
    /// its initial value (an inexact solve; 0 for none).
    pub fn solve_within<O: MultigridOperator>(
        &mut self,
        operator: &O,
        x: &mut Field,
        b: &mut Field,
        tolerance: f64,
        reduction: f64,
    ) -> SolveStats {
        if operator.is_singular() {
            operator.remove_mean(0, b);
        }
        let initial = operator.residual(0, x, b, &mut self.residuals[0]);
        let tolerance = tolerance.max(reduction * initial);
        let mut stats = SolveStats {
            cycles: 0,
            initial_residual: initial,
            final_residual: initial,
            converged: initial <= tolerance,
        };
        while !stats.converged && stats.cycles < self.settings.max_cycles {
            self.cycle(operator, x, b);
            stats.cycles += 1;
            stats.final_residual = operator.residual(0, x, b, &mut self.residuals[0]);
            stats.converged = stats.final_residual <= tolerance;
        }
        if operator.is_singular() {
            operator.remove_mean(0, x);
        }
        stats
    }

    /// One V-cycle on the finest level, updating `x` in place.
    pub fn cycle<O: MultigridOperator>(&mut self, operator: &O, x: &mut Field, b: &Field) {
        v_cycle(
            operator,
            &self.settings,
            0,
            x,
            b,
            &mut self.corrections[1..],
            &mut self.rhs[1..],
            &mut self.residuals[..],
        );
    }

    /// One symmetric V-cycle (the post-smoother in the reverse order) from $x = 0$: a fixed
    /// symmetric positive definite approximation $x \approx A^{-1}b$, whatever `settings` say.
    pub fn symmetric_cycle_from_zero<O: MultigridOperator>(
        &mut self,
        operator: &O,
        x: &mut Field,
        b: &Field,
    ) {
        let settings = MultigridSettings {
            symmetric: true,
            ..self.settings
        };
        x.fill(0.0);
        v_cycle(
            operator,
            &settings,
            0,
            x,
            b,
            &mut self.corrections[1..],
            &mut self.rhs[1..],
            &mut self.residuals[..],
        );
    }

    /// [`Multigrid::symmetric_cycle_from_zero`] for a right-hand side held within `near`, of
    /// which only the answer within `near` is wanted: each level works on the part of it that
    /// the answer there depends on ([`near_cycle`]), which for a sphere in a large box is a
    /// small part of the grid. Within `near` the answer is the whole cycle's, bit for bit;
    /// outside, it is not to be read.
    pub fn symmetric_cycle_from_zero_near<O: MultigridOperator>(
        &mut self,
        operator: &O,
        x: &mut Field,
        b: &Field,
        near: &Window,
    ) {
        let settings = MultigridSettings {
            symmetric: true,
            ..self.settings
        };
        x.fill(0.0);
        near_cycle(
            operator,
            &settings,
            0,
            (x, b),
            (near, near),
            &mut self.corrections[1..],
            &mut self.rhs[1..],
            &mut self.residuals[..],
        );
    }
}

/// `window` widened by `margin` along each axis, within the unknowns of `layout`: cut at a wall,
/// and the whole axis where it would cross a periodic seam (the growth wraps around).
fn widened(layout: &Layout, window: &Window, margin: usize) -> Window {
    std::array::from_fn(|a| {
        let (first, last) = layout.range[a];
        let (lo, hi) = window[a];
        let reaches = lo < first + margin || hi + margin > last;
        if reaches && layout.periodic[a] {
            (first, last)
        } else {
            (
                lo.saturating_sub(margin).max(first),
                (hi + margin).min(last),
            )
        }
    })
}

/// One symmetric V-cycle from zero per velocity component, `out[c]` ≈ `operators[c]`⁻¹ `b[c]`:
/// the fixed symmetric positive definite response of a viscous solve (`fluid::ViscousResponse`).
pub fn symmetric_cycles_from_zero<O: MultigridOperator>(
    multigrid: &mut [Multigrid; 3],
    operators: &[O; 3],
    b: &[Field; 3],
    out: &mut [Field; 3],
) {
    for ((engine, operator), (b, x)) in multigrid
        .iter_mut()
        .zip(operators)
        .zip(b.iter().zip(out.iter_mut()))
    {
        engine.symmetric_cycle_from_zero(operator, x, b);
    }
}

/// [`symmetric_cycles_from_zero`] where only part of each answer is wanted: `near[c]` holds the
/// support of `b[c]` and the unknowns of `out[c]` that are read. Inside it the answer is bit for
/// bit the whole cycle's; elsewhere it is not the cycle's. See
/// [`Multigrid::symmetric_cycle_from_zero_near`].
pub fn symmetric_cycles_from_zero_near<O: MultigridOperator>(
    multigrid: &mut [Multigrid; 3],
    operators: &[O; 3],
    b: &[Field; 3],
    out: &mut [Field; 3],
    near: &[Window; 3],
) {
    for (((engine, operator), (b, x)), near) in multigrid
        .iter_mut()
        .zip(operators)
        .zip(b.iter().zip(out.iter_mut()))
        .zip(near)
    {
        engine.symmetric_cycle_from_zero_near(operator, x, b, near);
    }
}

/// The recursive V-cycle on `level`; the slices start at `level + 1` (corrections, rhs) and at
/// `level` (residuals).
#[allow(clippy::too_many_arguments)]
fn v_cycle<O: MultigridOperator>(
    operator: &O,
    settings: &MultigridSettings,
    level: usize,
    x: &mut Field,
    b: &Field,
    corrections: &mut [Field],
    rhs: &mut [Field],
    residuals: &mut [Field],
) {
    if level + 1 == operator.levels() {
        operator.solve_coarsest(x, b);
        return;
    }
    operator.smooth(level, x, b, settings.pre_sweeps, SweepOrder::Forward);
    let (residual, coarser_residuals) = residuals.split_first_mut().expect("residual per level");
    operator.residual(level, x, b, residual);
    let (correction, coarser_corrections) = corrections.split_first_mut().expect("coarse level");
    let (coarse_rhs, coarser_rhs) = rhs.split_first_mut().expect("coarse level");
    operator.restrict(level, residual, coarse_rhs);
    correction.fill(0.0);
    v_cycle(
        operator,
        settings,
        level + 1,
        correction,
        coarse_rhs,
        coarser_corrections,
        coarser_rhs,
        coarser_residuals,
    );
    operator.prolong_add(level, correction, x);
    let post_order = if settings.symmetric {
        SweepOrder::Reverse
    } else {
        SweepOrder::Forward
    };
    operator.smooth(level, x, b, settings.post_sweeps, post_order);
}

/// The V-cycle on `level` from $x = 0$ for a right-hand side held within `source`, exact
/// within `target` only; the slices as in [`v_cycle`].
///
/// From $x = 0$ a red-black half-sweep spreads $x$ by at most one cell, so the pre-smoother's
/// $\nu_1$ sweeps leave it zero beyond `source` widened by $2\nu_1$, the residual zero beyond
/// one cell more, and the coarse right-hand side zero where no restriction tap reads that: the
/// coarse level's source. Backwards, the post-smoother's $\nu_2$ sweeps set the answer in
/// `target` from the prolonged one within $2\nu_2$ cells of it, which reads the coarse
/// correction where its prolongation taps reach: the coarse level's target. Each cell that is
/// updated gets the whole cycle's arithmetic, so within `target` the answer is the whole
/// cycle's bit for bit. The coarsest level is solved whole.
#[allow(clippy::too_many_arguments)]
fn near_cycle<O: MultigridOperator>(
    operator: &O,
    settings: &MultigridSettings,
    level: usize,
    (x, b): (&mut Field, &Field),
    (source, target): (&Window, &Window),
    corrections: &mut [Field],
    rhs: &mut [Field],
    residuals: &mut [Field],
) {
    if level + 1 == operator.levels() {
        operator.solve_coarsest(x, b);
        return;
    }
    let layout = operator.level_layout(level);
    let smoothed = widened(&layout, source, 2 * settings.pre_sweeps);
    operator.smooth_within(
        level,
        &smoothed,
        x,
        b,
        settings.pre_sweeps,
        SweepOrder::Forward,
    );
    let nonzero = widened(&layout, &smoothed, 1);
    let (residual, coarser_residuals) = residuals.split_first_mut().expect("residual per level");
    residual.fill(0.0);
    operator.residual_within(level, &nonzero, x, b, residual);
    let coarse_source = operator.coarse_window(level, &nonzero);
    let (coarse_rhs, coarser_rhs) = rhs.split_first_mut().expect("coarse level");
    coarse_rhs.fill(0.0);
    operator.restrict_within(level, &coarse_source, residual, coarse_rhs);
    let read = widened(&layout, target, 2 * settings.post_sweeps);
    let coarse_target = operator.prolong_reach(level, &read);
    let (correction, coarser_corrections) = corrections.split_first_mut().expect("coarse level");
    correction.fill(0.0);
    near_cycle(
        operator,
        settings,
        level + 1,
        (correction, coarse_rhs),
        (&coarse_source, &coarse_target),
        coarser_corrections,
        coarser_rhs,
        coarser_residuals,
    );
    operator.prolong_add_within(level, &read, correction, x);
    operator.smooth_within(
        level,
        &read,
        x,
        b,
        settings.post_sweeps,
        SweepOrder::Reverse,
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{uniform_axes, Centring};
    use crate::solvers::{AxisBc, DiffusionOperator, StencilOperator};

    /// A source filling `source` with values that vary from cell to cell.
    fn compact_source(cells: [usize; 3], source: &Window) -> Field {
        let mut b = Field::zeros(cells);
        for k in source[2].0..=source[2].1 {
            for j in source[1].0..=source[1].1 {
                for i in source[0].0..=source[0].1 {
                    b.set(i, j, k, ((7 * i + 3 * j + 5 * k) % 11) as f64 - 4.5);
                }
            }
        }
        b
    }

    /// The cycle near `source` (widened by 2) against the whole cycle: equal there, bit for bit.
    fn assert_near_is_whole<O: MultigridOperator>(operator: &O, source: &Window) {
        let layout = operator.level_layout(0);
        let b = compact_source(layout.cells, source);
        let near = widened(&layout, source, 2);
        let mut engine = Multigrid::new(operator, MultigridSettings::default());
        let (mut whole, mut part) = (Field::zeros(layout.cells), Field::zeros(layout.cells));
        engine.symmetric_cycle_from_zero(operator, &mut whole, &b);
        engine.symmetric_cycle_from_zero_near(operator, &mut part, &b, &near);
        let mut read = 0;
        for k in near[2].0..=near[2].1 {
            for j in near[1].0..=near[1].1 {
                for i in near[0].0..=near[0].1 {
                    assert_eq!(part.at(i, j, k), whole.at(i, j, k), "at {i}, {j}, {k}");
                    read += 1;
                }
            }
        }
        assert!(
            read < layout.unknowns() / 2,
            "the test's window is most of the grid"
        );
        assert!(whole.data.iter().any(|&v| v != 0.0));
    }

    /// σ − ∇·(k∇) with σ = 20 and k varying by two decades from cell to cell.
    fn uneven_diffusion(layout: Layout, bc: [[AxisBc; 2]; 3]) -> DiffusionOperator {
        let mut diffusion =
            DiffusionOperator::new(layout, &uniform_axes(layout.cells, [0.1; 3]), bc);
        for a in 0..3 {
            let k = diffusion.coefficients_mut(a);
            for (n, value) in k.data.iter_mut().enumerate() {
                *value = 1.0 + 100.0 * ((n % 13) as f64 / 13.0).powi(4);
            }
        }
        diffusion.assemble(20.0);
        diffusion
    }

    #[test]
    fn a_cycle_near_a_compact_source_is_the_whole_cycle_there() {
        // The layout and its boundaries: walls (Dirichlet) where an axis is not periodic.
        let grid = |cells, centring, periodic: [bool; 3]| {
            let bc = periodic.map(|p| {
                [if p {
                    AxisBc::Periodic
                } else {
                    AxisBc::Dirichlet
                }; 2]
            });
            (Layout::new(cells, centring, periodic), bc)
        };
        // A face-centred x component: periodic along x and z, walls along y.
        let (layout, bc) = grid(
            [32, 24, 40],
            [Centring::Node, Centring::Cell, Centring::Cell],
            [true, false, true],
        );
        let helmholtz =
            StencilOperator::new(layout, &uniform_axes(layout.cells, [0.1; 3]), bc, 20.0, 1.0);
        // In the middle, against a wall, and across the periodic seam along z.
        for source in [
            [(12, 17), (9, 14), (15, 22)],
            [(12, 17), (1, 5), (15, 22)],
            [(12, 17), (9, 14), (37, 40)],
        ] {
            assert_near_is_whole(&helmholtz, &source);
        }
        // A variable coefficient, as the yield-stress response's diagonal blocks have.
        let diffusion = uneven_diffusion(layout, bc);
        assert_near_is_whole(&diffusion, &[(12, 17), (9, 14), (15, 22)]);
        // A grid large enough that the coarser levels work on part of theirs too.
        let (large, bc) = grid(
            [96, 64, 80],
            [Centring::Cell, Centring::Cell, Centring::Node],
            [true, true, false],
        );
        let helmholtz =
            StencilOperator::new(large, &uniform_axes(large.cells, [0.1; 3]), bc, 20.0, 1.0);
        assert_near_is_whole(&helmholtz, &[(40, 49), (20, 29), (30, 39)]);
        assert_near_is_whole(
            &uneven_diffusion(large, bc),
            &[(40, 49), (20, 29), (30, 39)],
        );
    }
}
