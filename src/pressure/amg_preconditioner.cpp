#include "pressure/amg_preconditioner.hpp"

#include <HYPRE.h>
#include <HYPRE_IJ_mv.h>
#include <HYPRE_parcsr_ls.h>
#include <_hypre_parcsr_mv.h>
#include <mpi.h>

#include <cstdlib>
#include <cstring>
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
}  // namespace

struct AmgPreconditioner::Hypre {
  hypre_ParCSRMatrix* matrix = nullptr;
  HYPRE_IJVector ij_b = nullptr, ij_x = nullptr;
  HYPRE_ParVector b = nullptr, x = nullptr;
  HYPRE_Solver amg = nullptr;
  std::vector<HYPRE_Int> diag_i, diag_j;
  std::vector<double> diag_data;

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
    HYPRE_BoomerAMGSetMaxIter(amg, 1);  // one V-cycle per application
    HYPRE_BoomerAMGSetTol(amg, 0.0);
    // Chosen on the flume at 100k particles and the Lobovsky dam break at H/dx = 60 (README,
    // "Linear solvers"): against symmetric Gauss-Seidel and standard coarsening, one forward
    // sweep and aggressive coarsening on the first level cost a few more iterations and less
    // time (dam break: 6.1 iterations and 7.0 ms a solve against 4.7 and 10.6 ms).
    HYPRE_BoomerAMGSetCoarsenType(amg, 10);        // HMIS
    HYPRE_BoomerAMGSetAggNumLevels(amg, 1);        // aggressive coarsening on the first level
    HYPRE_BoomerAMGSetInterpType(amg, 6);          // extended+i
    HYPRE_BoomerAMGSetPMaxElmts(amg, 4);           // interpolation truncated to 4 entries a row
    HYPRE_BoomerAMGSetStrongThreshold(amg, 0.25);  // the usual value in 2D
    HYPRE_BoomerAMGSetRelaxType(amg, 3);           // hybrid Gauss-Seidel, one forward sweep
    HYPRE_BoomerAMGSetNumSweeps(amg, 1);
    check(HYPRE_BoomerAMGSetup(amg, reinterpret_cast<HYPRE_ParCSRMatrix>(matrix), b, x), "BoomerAMGSetup");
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
  rows_ = a.rows;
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
  // The V-cycle reads r and writes z in place: hypre's vectors lend their shells for the call
  // (the cycle only reads its right-hand side).
  hypre_Vector* b = hypre_ParVectorLocalVector(reinterpret_cast<hypre_ParVector*>(h.b));
  hypre_Vector* x = hypre_ParVectorLocalVector(reinterpret_cast<hypre_ParVector*>(h.x));
  double* const b_own = hypre_VectorData(b);
  double* const x_own = hypre_VectorData(x);
  hypre_VectorData(b) = const_cast<double*>(r);
  hypre_VectorData(x) = z;
  std::memset(z, 0, rows_ * sizeof(double));  // the V-cycle starts from zero
  HYPRE_BoomerAMGSolve(h.amg, reinterpret_cast<HYPRE_ParCSRMatrix>(h.matrix), h.b, h.x);
  HYPRE_ClearAllErrors();  // "not converged" within one cycle is the intended use, not an error
  hypre_VectorData(b) = b_own;
  hypre_VectorData(x) = x_own;
}

}  // namespace isph
