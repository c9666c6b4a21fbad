#include "pressure/amg_preconditioner.hpp"

#include <HYPRE.h>
#include <HYPRE_IJ_mv.h>
#include <HYPRE_parcsr_ls.h>
#include <_hypre_parcsr_ls.h>
#include <_hypre_parcsr_mv.h>
#include <mpi.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "core/work_array.hpp"

namespace isph {

namespace {
// Debian's hypre is built on MPI: one process is one rank of MPI_COMM_WORLD. MPI is started the
// first time a hierarchy is needed (so runs without AMG never start it) and finalised at exit.
void ensure_mpi() {
  static std::once_flag once;
  std::call_once(once, [] {
    int started = 0;
    MPI_Initialized(&started);
    if (!started) {
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      std::atexit([] {
        int finalised = 0;
        MPI_Finalized(&finalised);
        if (!finalised) MPI_Finalize();
      });
    }
    HYPRE_Init();
  });
}

void check(HYPRE_Int code, const char* what) {
  if (code != 0) {
    HYPRE_ClearAllErrors();
    throw std::runtime_error(std::string("hypre: ") + what + " failed");
  }
}

// The V-cycle's kernels, on a CSR matrix with the position of each row's diagonal entry. They give
// the same result on any number of threads: rows are computed apart, and the Gauss-Seidel sweep
// works in a fixed number of blocks of rows.
struct CsrView {
  std::size_t n;
  const HYPRE_Int *row_start, *col;
  const double* val;
  const HYPRE_Int* diag;
};

// Levels smaller than this run on one thread (a parallel region costs more than their rows).
constexpr std::size_t parallel_rows = 8192;

// Blocks of the hybrid Gauss-Seidel sweep: Gauss-Seidel within a block, Jacobi between blocks. A
// count fixed by the rows alone (at most 64, of at least 1024 rows), so that the sweep does not
// depend on the threads that share the blocks; one block, plain Gauss-Seidel, below the size
// that runs in parallel (the blocks, run one after the other, cost 20 % more time a solve than
// Gauss-Seidel on the Lobovsky case at H/dx 60).
std::size_t sweep_blocks(std::size_t n) { return n < parallel_rows ? 1 : std::min<std::size_t>(n / 1024, 64); }

// The rows [r0, r1) of one forward sweep on A x = b, in blocks: a row reads the entries swept
// before it in its block, and those of the rows below r0 (swept earlier in the same sweep), as
// they are now, and the other entries as they were before the sweep: x_old, or 0 in a sweep from
// x = 0 (FromZero; x is then not read before it is written). x_r += (b - A x)_r / a_rr, so that
// the diagonal needs no test.
template <bool FromZero>
void sweep_rows(const CsrView& a, const double* b, double* x, const double* x_old, std::size_t r0,
                std::size_t r1) {
  const std::size_t blocks = sweep_blocks(r1 - r0);
#pragma omp parallel for schedule(static) if (blocks > 1)
  for (std::size_t q = 0; q < blocks; ++q) {
    const std::size_t lo = r0 + (r1 - r0) * q / blocks, hi = r0 + (r1 - r0) * (q + 1) / blocks;
    if (FromZero) std::fill(x + lo, x + hi, 0.0);
    for (std::size_t r = lo; r < hi; ++r) {
      double s = b[r];
      for (HYPRE_Int k = a.row_start[r]; k < a.row_start[r + 1]; ++k) {
        const std::size_t c = std::size_t(a.col[k]);
        const bool now = c < r0 || c - lo < hi - lo;
        s -= a.val[k] * (now ? x[c] : FromZero ? 0.0 : x_old[c]);
      }
      x[r] += s / a.val[a.diag[r]];
    }
  }
}

// One forward sweep on A x = b, from x (x_old a scratch array of A's size) or from x = 0 (x_old
// null), the rows from `late` on after the others: on the finest level those are the PPE's wall
// rows, which extrapolate the fluid's pressure (Eq. 20) and so need the fluid's swept values (with
// them in blocks of their own beside the fluid's, BiCGSTAB took 4.3 iterations a solve in the
// 400k flume instead of 2.5).
void sweep(const CsrView& a, const double* b, double* x, double* x_old, std::size_t late) {
  late = std::min(late, a.n);
  if ((late == 0 || sweep_blocks(late) == 1) && (late == a.n || sweep_blocks(a.n - late) == 1)) {
    // One block a phase: Gauss-Seidel in the rows' order, every entry read as it is now.
    if (!x_old) std::fill(x, x + a.n, 0.0);
    for (std::size_t r = 0; r < a.n; ++r) {
      double s = b[r];
      for (HYPRE_Int k = a.row_start[r]; k < a.row_start[r + 1]; ++k) s -= a.val[k] * x[a.col[k]];
      x[r] += s / a.val[a.diag[r]];
    }
    return;
  }
  if (!x_old) {
    if (late > 0) sweep_rows<true>(a, b, x, nullptr, 0, late);
    if (late < a.n) sweep_rows<true>(a, b, x, nullptr, late, a.n);
    return;
  }
#pragma omp parallel for schedule(static) if (a.n >= parallel_rows)
  for (std::size_t r = 0; r < a.n; ++r) x_old[r] = x[r];
  if (late > 0) sweep_rows<false>(a, b, x, x_old, 0, late);
  if (late < a.n) sweep_rows<false>(a, b, x, x_old, late, a.n);
}

// res = b - A x.
void residual(const CsrView& a, const double* b, const double* x, double* res) {
#pragma omp parallel for schedule(static) if (a.n >= parallel_rows)
  for (std::size_t r = 0; r < a.n; ++r) {
    double s = b[r];
    for (HYPRE_Int k = a.row_start[r]; k < a.row_start[r + 1]; ++k) s -= a.val[k] * x[a.col[k]];
    res[r] = s;
  }
}

// coarse = P^T fine (one pass over P's rows, in order: the sums' order is fixed).
void restrict_to(const CsrView& p, const double* fine, double* coarse, std::size_t coarse_rows) {
  std::fill(coarse, coarse + coarse_rows, 0.0);
  for (std::size_t f = 0; f < p.n; ++f) {
    const double v = fine[f];
    for (HYPRE_Int k = p.row_start[f]; k < p.row_start[f + 1]; ++k) coarse[p.col[k]] += p.val[k] * v;
  }
}

// fine += P coarse.
void interpolate_add(const CsrView& p, const double* coarse, double* fine) {
#pragma omp parallel for schedule(static) if (p.n >= parallel_rows)
  for (std::size_t f = 0; f < p.n; ++f) {
    double s = 0.0;
    for (HYPRE_Int k = p.row_start[f]; k < p.row_start[f + 1]; ++k) s += p.val[k] * coarse[p.col[k]];
    fine[f] += s;
  }
}

CsrView view_of(hypre_ParCSRMatrix* m, const HYPRE_Int* diag) {
  hypre_CSRMatrix* d = hypre_ParCSRMatrixDiag(m);
  return {std::size_t(hypre_CSRMatrixNumRows(d)), hypre_CSRMatrixI(d), hypre_CSRMatrixJ(d), hypre_CSRMatrixData(d), diag};
}
}  // namespace

struct AmgPreconditioner::Hypre {
  hypre_ParCSRMatrix* matrix = nullptr;
  HYPRE_IJVector ij_b = nullptr, ij_x = nullptr;
  HYPRE_ParVector b = nullptr, x = nullptr;
  HYPRE_Solver amg = nullptr;
  std::vector<HYPRE_Int> diag_i, diag_j;
  std::vector<double> diag_data;

  // hypre's hierarchy as the V-cycle reads it: the levels below the finest (their matrices and
  // the interpolation from each to the level above), the coarsest level's LU factors, and the
  // cycle's vectors. The finest level's matrix is the current step's (setup()'s).
  struct Level {
    CsrView a{}, p{};  // A of this level; P from it to the level above
    std::vector<HYPRE_Int> diag;
    std::vector<double> b, x;
  };
  std::vector<Level> levels;
  Eigen::PartialPivLU<Eigen::MatrixXd> coarsest;
  CsrView fine{};  // the finest level: the current matrix, as hypre sees it (wrap_matrix)
  // One scratch array for every level: a level's residual until it is restricted, and its
  // iterate before the sweep on the way up (their uses do not overlap).
  std::vector<double> scratch;

  ~Hypre() {
    destroy_solver();
    destroy_matrix();
    destroy_vectors();
  }
  void destroy_solver() {
    if (amg) HYPRE_BoomerAMGDestroy(amg);
    amg = nullptr;
  }
  void destroy_matrix() {
    if (matrix) {
      // The shell only: its diagonal block's arrays are the caller's or diag_i, diag_j and
      // diag_data (hypre frees a CSR matrix's row pointers even where it does not own the data).
      hypre_CSRMatrix* d = hypre_ParCSRMatrixDiag(matrix);
      hypre_CSRMatrixI(d) = nullptr;
      hypre_CSRMatrixJ(d) = nullptr;
      hypre_CSRMatrixData(d) = nullptr;
      hypre_ParCSRMatrixDestroy(matrix);
    }
    matrix = nullptr;
  }
  void destroy_vectors() {
    if (ij_b) HYPRE_IJVectorDestroy(ij_b);
    if (ij_x) HYPRE_IJVectorDestroy(ij_x);
    ij_b = ij_x = nullptr;
    b = x = nullptr;
  }

  void make_vectors(std::size_t n) {
    destroy_vectors();
    const HYPRE_BigInt last = HYPRE_BigInt(n) - 1;
    for (HYPRE_IJVector* v : {&ij_b, &ij_x}) {
      check(HYPRE_IJVectorCreate(MPI_COMM_WORLD, 0, last, v), "IJVectorCreate");
      check(HYPRE_IJVectorSetObjectType(*v, HYPRE_PARCSR), "IJVectorSetObjectType");
      check(HYPRE_IJVectorInitialize(*v), "IJVectorInitialize");
      check(HYPRE_IJVectorAssemble(*v), "IJVectorAssemble");
    }
    void* object = nullptr;
    check(HYPRE_IJVectorGetObject(ij_b, &object), "IJVectorGetObject");
    b = static_cast<HYPRE_ParVector>(object);
    check(HYPRE_IJVectorGetObject(ij_x, &object), "IJVectorGetObject");
    x = static_cast<HYPRE_ParVector>(object);
  }

  // hypre's matrix: a shell over `a`'s own arrays where each row has its diagonal entry first,
  // else over a copy kept here with the diagonal moved to the front (kept, so that no step
  // allocates and first-touches a new copy once the buffers have grown).
  void wrap_matrix(const CsrMatrix& a) {
    static_assert(sizeof(HYPRE_Int) == sizeof(std::uint32_t), "hypre's indices are 32-bit here");
    destroy_matrix();
    const std::size_t n = a.rows, nnz = a.nnz();
    bool diagonal_first = true;
    for (std::size_t r = 0; r < n && diagonal_first; ++r) diagonal_first = a.diag[r] == a.row_start[r];
    HYPRE_Int *i_array, *j_array;
    double* data;
    if (diagonal_first) {
      // uint32 and int32 are the signed and unsigned forms of one type: they may alias.
      i_array = reinterpret_cast<HYPRE_Int*>(const_cast<std::uint32_t*>(a.row_start.data()));
      j_array = reinterpret_cast<HYPRE_Int*>(const_cast<std::uint32_t*>(a.col.data()));
      data = const_cast<double*>(a.val.data());
    } else {
      resize_for_overwrite(diag_i, n + 1);
      resize_for_overwrite(diag_j, nnz);
      resize_for_overwrite(diag_data, nnz);
      std::size_t k = 0;
      for (std::size_t r = 0; r < n; ++r) {
        diag_i[r] = HYPRE_Int(k);
        diag_j[k] = HYPRE_Int(r);
        diag_data[k++] = a.val[a.diag[r]];
        for (std::uint32_t e = a.row_start[r]; e < a.row_start[r + 1]; ++e) {
          if (e == a.diag[r]) continue;
          diag_j[k] = HYPRE_Int(a.col[e]);
          diag_data[k++] = a.val[e];
        }
      }
      diag_i[n] = HYPRE_Int(k);
      i_array = diag_i.data();
      j_array = diag_j.data();
      data = diag_data.data();
    }
    fine = CsrView{n, i_array, j_array, data, i_array};  // each row's diagonal is its first entry
    HYPRE_BigInt starts[2] = {0, HYPRE_BigInt(n)};
    matrix = hypre_ParCSRMatrixCreate(MPI_COMM_WORLD, HYPRE_BigInt(n), HYPRE_BigInt(n), starts, starts, 0,
                                      HYPRE_Int(nnz), 0);
    hypre_CSRMatrix* d = hypre_ParCSRMatrixDiag(matrix);
    hypre_CSRMatrixI(d) = i_array;
    hypre_CSRMatrixJ(d) = j_array;
    hypre_CSRMatrixData(d) = data;
    hypre_CSRMatrixOwnsData(d) = 0;
    hypre_CSRMatrixInitialize(hypre_ParCSRMatrixOffd(matrix));
    hypre_ParCSRMatrixSetNumNonzeros(matrix);
    hypre_MatvecCommPkgCreate(matrix);
  }

  void build_hierarchy() {
    destroy_solver();
    check(HYPRE_BoomerAMGCreate(&amg), "BoomerAMGCreate");
    HYPRE_BoomerAMGSetPrintLevel(amg, 0);
    // Chosen on the flume at 100k particles and the Lobovsky dam break at H/dx = 60 (README,
    // "Linear solvers"): against symmetric Gauss-Seidel and standard coarsening, one forward
    // sweep and aggressive coarsening on the first level cost a few more iterations and less
    // time (dam break: 6.1 iterations and 7.0 ms a solve against 4.7 and 10.6 ms).
    HYPRE_BoomerAMGSetCoarsenType(amg, 10);        // HMIS
    HYPRE_BoomerAMGSetAggNumLevels(amg, 1);        // aggressive coarsening on the first level
    HYPRE_BoomerAMGSetInterpType(amg, 6);          // extended+i
    HYPRE_BoomerAMGSetPMaxElmts(amg, 4);           // interpolation truncated to 4 entries a row
    HYPRE_BoomerAMGSetStrongThreshold(amg, 0.25);  // the usual value in 2D
    // hypre's own cycle (one forward hybrid Gauss-Seidel sweep down and up): apply() runs the
    // same cycle itself, on every thread; these two options are what it follows.
    HYPRE_BoomerAMGSetRelaxType(amg, 3);
    HYPRE_BoomerAMGSetNumSweeps(amg, 1);
    check(HYPRE_BoomerAMGSetup(amg, reinterpret_cast<HYPRE_ParCSRMatrix>(matrix), b, x), "BoomerAMGSetup");
    read_hierarchy();
  }

  void read_hierarchy() {
    hypre_ParAMGData* data = reinterpret_cast<hypre_ParAMGData*>(amg);
    const int count = hypre_ParAMGDataNumLevels(data);
    hypre_ParCSRMatrix** a = hypre_ParAMGDataAArray(data);
    hypre_ParCSRMatrix** p = hypre_ParAMGDataPArray(data);
    levels.assign(std::size_t(std::max(count - 1, 0)), Level{});
    for (int l = 1; l < count; ++l) {
      Level& v = levels[std::size_t(l - 1)];
      hypre_CSRMatrix* d = hypre_ParCSRMatrixDiag(a[l]);
      const std::size_t n = std::size_t(hypre_CSRMatrixNumRows(d));
      v.diag.assign(n, -1);
      for (std::size_t r = 0; r < n; ++r)
        for (HYPRE_Int k = hypre_CSRMatrixI(d)[r]; k < hypre_CSRMatrixI(d)[r + 1]; ++k)
          if (std::size_t(hypre_CSRMatrixJ(d)[k]) == r) { v.diag[r] = k; break; }
      v.a = view_of(a[l], v.diag.data());
      v.p = view_of(p[l - 1], nullptr);
      for (std::vector<double>* w : {&v.b, &v.x}) w->assign(n, 0.0);
    }
    // The coarsest level is solved exactly (hypre's choice too, Gaussian elimination).
    hypre_CSRMatrix* d = hypre_ParCSRMatrixDiag(a[count - 1]);
    const Eigen::Index m = hypre_CSRMatrixNumRows(d);
    Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(m, m);
    for (Eigen::Index r = 0; r < m; ++r)
      for (HYPRE_Int k = hypre_CSRMatrixI(d)[r]; k < hypre_CSRMatrixI(d)[r + 1]; ++k)
        dense(r, hypre_CSRMatrixJ(d)[k]) += hypre_CSRMatrixData(d)[k];
    coarsest.compute(dense);
  }
};

AmgPreconditioner::AmgPreconditioner(AmgParameters params) : params_(params), hypre_(std::make_unique<Hypre>()) {
  if (params_.setup_interval < 1) throw std::invalid_argument("AMG setup interval must be at least 1");
}

AmgPreconditioner::~AmgPreconditioner() = default;

void AmgPreconditioner::setup(const CsrMatrix& a) {
  ensure_mpi();
  Hypre& h = *hypre_;
  const bool resized = !h.b || a.rows != std::size_t(hypre_ParVectorGlobalSize(reinterpret_cast<hypre_ParVector*>(h.b)));
  if (resized) h.make_vectors(a.rows);
  h.wrap_matrix(a);  // the fine level always smooths with this step's matrix
  const bool rebuild = resized || rebuilds_next();
  if (rebuild) {
    h.build_hierarchy();
    ++setups_;
    solves_since_setup_ = 0;
  }
  ++solves_since_setup_;
}

void AmgPreconditioner::apply(const double* r, double* z) const {
  Hypre& h = *hypre_;
  const CsrView& fine = h.fine;
  if (h.levels.empty()) {  // one level: the exact solve of the hierarchy's matrix
    Eigen::Map<Eigen::VectorXd>(z, Eigen::Index(fine.n)) =
        h.coarsest.solve(Eigen::Map<const Eigen::VectorXd>(r, Eigen::Index(fine.n)));
    return;
  }
  // V(1, 1) from z = 0: a forward sweep on the way down, the coarsest level solved, a forward
  // sweep on the way up (hypre's relaxation type 3 on one thread, in blocks here).
  h.scratch.resize(fine.n);
  double* const scratch = h.scratch.data();
  sweep(fine, r, z, nullptr, late_rows_);
  residual(fine, r, z, scratch);
  restrict_to(h.levels[0].p, scratch, h.levels[0].b.data(), h.levels[0].b.size());
  const std::size_t last = h.levels.size() - 1;
  for (std::size_t l = 0; l < last; ++l) {
    Hypre::Level& v = h.levels[l];
    sweep(v.a, v.b.data(), v.x.data(), nullptr, v.a.n);
    residual(v.a, v.b.data(), v.x.data(), scratch);
    restrict_to(h.levels[l + 1].p, scratch, h.levels[l + 1].b.data(), h.levels[l + 1].b.size());
  }
  Hypre::Level& c = h.levels[last];
  Eigen::Map<Eigen::VectorXd>(c.x.data(), Eigen::Index(c.x.size())) =
      h.coarsest.solve(Eigen::Map<const Eigen::VectorXd>(c.b.data(), Eigen::Index(c.b.size())));
  for (std::size_t l = last; l-- > 0;) {
    Hypre::Level& v = h.levels[l];
    interpolate_add(h.levels[l + 1].p, h.levels[l + 1].x.data(), v.x.data());
    sweep(v.a, v.b.data(), v.x.data(), scratch, v.a.n);
  }
  interpolate_add(h.levels[0].p, h.levels[0].x.data(), z);
  sweep(fine, r, z, scratch, late_rows_);
}

}  // namespace isph
