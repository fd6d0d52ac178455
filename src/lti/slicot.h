#pragma once
// C prototypes of the SLICOT (Fortran 77) routines the lti module calls. Internal: only src/lti uses them.
//
// Calling convention of gfortran on this platform:
//   - symbol name lower case with a trailing underscore;
//   - every argument by pointer (scalars too); INTEGER is 32-bit int, DOUBLE PRECISION double,
//     COMPLEX*16 std::complex<double> (layout-compatible with Fortran's);
//   - matrices column-major with an explicit leading dimension (Eigen's default storage);
//   - each CHARACTER argument adds a hidden length argument, passed by value as size_t after all the
//     visible arguments, in the order the character arguments appear.
// The argument lists are those of SLICOT 5.0 as shipped by Debian (libslicot-dev 5.0+20101122): AB13DD
// there has no BWORK argument (release 4.5 had one). Checked against the shared library's disassembly:
// INFO is read as the 26th argument of ab13dd_, the 19th of ab13bd_ and the 20th of sb03md_.
#include <complex>
#include <cstddef>

extern "C" {

// L-infinity norm of G(lambda) = C (lambda E - A)^-1 B + D (Bruinsma-Steinbuch iteration).
void ab13dd_(const char* dico, const char* jobe, const char* equil, const char* jobd, const int* n, const int* m,
             const int* p, double* fpeak, double* a, const int* lda, double* e, const int* lde, double* b,
             const int* ldb, double* c, const int* ldc, double* d, const int* ldd, double* gpeak,
             const double* tol, int* iwork, double* dwork, const int* ldwork, std::complex<double>* cwork,
             const int* lcwork, int* info, std::size_t dico_len, std::size_t jobe_len, std::size_t equil_len,
             std::size_t jobd_len);

// H2 or L2 norm of G(s) = C (s I - A)^-1 B + D; a DOUBLE PRECISION FUNCTION (value returned in xmm0).
// A, B, C, D are overwritten.
double ab13bd_(const char* dico, const char* jobn, const int* n, const int* m, const int* p, double* a,
               const int* lda, double* b, const int* ldb, double* c, const int* ldc, double* d, const int* ldd,
               int* nq, const double* tol, double* dwork, const int* ldwork, int* iwarn, int* info,
               std::size_t dico_len, std::size_t jobn_len);

// Lyapunov equation op(A)^T X + X op(A) = scale C (DICO = 'C'); C is overwritten by X, A by its Schur form.
void sb03md_(const char* dico, const char* job, const char* fact, const char* trana, const int* n, double* a,
             const int* lda, double* u, const int* ldu, double* c, const int* ldc, double* scale, double* sep,
             double* ferr, double* wr, double* wi, int* iwork, double* dwork, const int* ldwork, int* info,
             std::size_t dico_len, std::size_t job_len, std::size_t fact_len, std::size_t trana_len);

}  // extern "C"
