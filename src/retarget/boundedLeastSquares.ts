// Bounded least squares: w = argmin ‖A w − b‖² + λ‖w‖², 0 ≤ w ≤ 1, by projected coordinate descent (exact
// per-coordinate minimisation, then clamping; converges for this convex box-constrained problem). Small
// problems only (tens of unknowns), solved every frame with no allocation.

export class BoundedLeastSquares {
  /** Gram matrix AᵀA + λI, [n, n] row-major. */
  private readonly gram: Float64Array;
  private readonly columns: Float64Array;
  private readonly rhs: Float64Array;
  readonly unknowns: number;
  readonly equations: number;

  /**
   * @param matrix A as columns: `columns[j]` is unknown j's effect on each equation, [n][m]
   * @param ridge λ ≥ 0: prefers small weights where columns are redundant
   */
  constructor(columns: readonly (readonly number[])[], ridge = 1e-4) {
    this.unknowns = columns.length;
    this.equations = columns[0]?.length ?? 0;
    this.columns = new Float64Array(this.unknowns * this.equations);
    columns.forEach((column, j) => {
      if (column.length !== this.equations) throw new Error('every column needs one entry per equation');
      this.columns.set(column, j * this.equations);
    });
    this.gram = new Float64Array(this.unknowns * this.unknowns);
    for (let i = 0; i < this.unknowns; i++) {
      for (let j = 0; j < this.unknowns; j++) {
        let sum = i === j ? ridge : 0;
        for (let k = 0; k < this.equations; k++) {
          sum += this.columns[i * this.equations + k]! * this.columns[j * this.equations + k]!;
        }
        this.gram[i * this.unknowns + j] = sum;
      }
    }
    this.rhs = new Float64Array(this.unknowns);
  }

  /** Solves for `target` (length m) into `weights` (length n, also the warm start). */
  solve(target: ArrayLike<number>, weights: Float64Array, sweeps = 60): Float64Array {
    const n = this.unknowns;
    for (let j = 0; j < n; j++) {
      let sum = 0;
      for (let k = 0; k < this.equations; k++) sum += this.columns[j * this.equations + k]! * target[k]!;
      this.rhs[j] = sum;
    }
    for (let sweep = 0; sweep < sweeps; sweep++) {
      let change = 0;
      for (let j = 0; j < n; j++) {
        const diagonal = this.gram[j * n + j]!;
        if (diagonal <= 0) continue;
        let residual = this.rhs[j]!;
        for (let i = 0; i < n; i++) if (i !== j) residual -= this.gram[j * n + i]! * weights[i]!;
        const next = Math.min(1, Math.max(0, residual / diagonal));
        change = Math.max(change, Math.abs(next - weights[j]!));
        weights[j] = next;
      }
      if (change < 1e-6) break;
    }
    return weights;
  }
}
