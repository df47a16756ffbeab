#pragma once
// Dense kernels of the OA evaluators on raw, caller-owned storage (no allocation): the Cholesky
// factor of Cov(d',d') and the whitening solve L⁻¹ H of Eq. 5.19. Internal to areabench_oa.
//
// Storage conventions. "Row-major upper" R (R(i,j) at R[i*ld + j], j >= i) is the same memory as
// Eigen's column-major lower L = Rᵀ, so these kernels and Eigen's triangularView<Lower> on a
// column-major matrix see one factor. A triangular operand T is addressed as T(j,k) =
// T[j*tjs + k*tks] so either layout can be passed.
//
// Each kernel has an AVX2/FMA version chosen at run time (the build targets baseline x86-64) and a
// portable one; both do the same arithmetic in the same order up to FMA contraction.

namespace areabench::oa::kern {

bool have_avx2();

// C(r,c) -= Σ_i A(r,i) B(i,c) for r < rows, c < w, i < k; A(r,i) = A[r*ars + i*ais], B and C
// row-major. With add = true, += instead.
void gemm_sub(int rows, int w, int k, const double* A, long ars, long ais, const double* B, long ldb, double* C,
              long ldc, bool add = false);

// X <- T⁻¹ X for T lower triangular (m x m), X row-major m x w; returns ||X||²_F after the solve
// when norm is true (else 0). Blocked: the off-diagonal blocks go through gemm_sub.
double trsm_lower_rows(int m, int w, const double* T, long tjs, long tks, double* X, long ldx, bool norm);

// In-place Cholesky A = RᵀR of the symmetric positive-definite m x m matrix whose upper triangle
// is stored row-major in A (= the lower triangle column-major); on return the upper triangle holds
// R (= L column-major). The strict lower triangle (row-major) is used as scratch. Returns false
// when a pivot is not positive (the matrix is not positive definite), A then partly overwritten.
bool cholesky_upper_rows(int m, double* A, long lda);

}  // namespace areabench::oa::kern
