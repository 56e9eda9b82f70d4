/* SPDX-License-Identifier: MIT */
/* expm: the tests' own matrix exponential, independent of src/lti.c: a
 * Taylor series with scaling and squaring after balancing, and the state
 * of x' = A x + b from it; in long double (truth_state) and, for the stiff
 * designs where squaring 30 times costs 2^30 units of rounding, in binary128
 * (truth_state_q, GCC's __float128, plain arithmetic only). */
#ifndef DEPLOYSIM_TEST_EXPM_H
#define DEPLOYSIM_TEST_EXPM_H

#include <string.h>

#define NM 8 /* the largest matrix here */

__extension__ typedef __float128 expm_f128;

#define EXPM_ABS(x) ((x) < 0 ? -(x) : (x))

/* E = exp(M t), M m x m: scale by 2^-s until the norm is below 1/8, 22
 * Taylor terms (the remainder is below 8^-23 / 23! = 1.5e-43), square s
 * times.
 * balance: D^-1 M D with powers of two in D so that each row and column
 * have like norms (Parlett and Reinsch, as LAPACK's gebal without
 * permuting); the oscillator's [[0, 1], [-w^2, -c]] becomes [[0, w], [-w, -c]].
 * truth_state: x(t) by the augmented matrix [[A, b], [0, 0]], balanced. */
#define EXPM_DEFINE(T, SUF)                                                                   \
    static inline void expm_##SUF(int m, const T *M, T t, T *E)                               \
    {                                                                                         \
        T nrm = 0, A[NM * NM], Tk[NM * NM], S[NM * NM], P[NM * NM];                           \
        for (int i = 0; i < m; i++) {                                                         \
            T r = 0;                                                                          \
            for (int j = 0; j < m; j++)                                                       \
                r += EXPM_ABS(M[i * m + j] * t);                                              \
            if (r > nrm)                                                                      \
                nrm = r;                                                                      \
        }                                                                                     \
        T sc = t;                                                                             \
        int s = 0;                                                                            \
        while (nrm > (T)0.125) {                                                              \
            nrm /= 2;                                                                         \
            sc /= 2;                                                                          \
            s++;                                                                              \
        }                                                                                     \
        for (int i = 0; i < m * m; i++) {                                                     \
            A[i] = M[i] * sc;                                                                 \
            S[i] = Tk[i] = (i % (m + 1) == 0) ? (T)1 : (T)0;                                  \
        }                                                                                     \
        for (int k = 1; k <= 22; k++) {                                                       \
            for (int i = 0; i < m; i++)                                                       \
                for (int j = 0; j < m; j++) {                                                 \
                    T v = 0;                                                                  \
                    for (int l = 0; l < m; l++)                                               \
                        v += Tk[i * m + l] * A[l * m + j];                                    \
                    P[i * m + j] = v / k;                                                     \
                }                                                                             \
            memcpy(Tk, P, sizeof(T) * (size_t)(m * m));                                       \
            for (int i = 0; i < m * m; i++)                                                   \
                S[i] += Tk[i];                                                                \
        }                                                                                     \
        for (int q = 0; q < s; q++) {                                                         \
            for (int i = 0; i < m; i++)                                                       \
                for (int j = 0; j < m; j++) {                                                 \
                    T v = 0;                                                                  \
                    for (int l = 0; l < m; l++)                                               \
                        v += S[i * m + l] * S[l * m + j];                                     \
                    P[i * m + j] = v;                                                         \
                }                                                                             \
            memcpy(S, P, sizeof(T) * (size_t)(m * m));                                        \
        }                                                                                     \
        memcpy(E, S, sizeof(T) * (size_t)(m * m));                                            \
    }                                                                                         \
    static inline void balance_##SUF(int m, T *M, T *D)                                       \
    {                                                                                         \
        for (int i = 0; i < m; i++)                                                           \
            D[i] = 1;                                                                         \
        for (int sweep = 0; sweep < 50; sweep++) {                                            \
            int done = 1;                                                                     \
            for (int i = 0; i < m; i++) {                                                     \
                T c = 0, r = 0;                                                               \
                for (int j = 0; j < m; j++)                                                   \
                    if (j != i) {                                                             \
                        c += EXPM_ABS(M[j * m + i]);                                          \
                        r += EXPM_ABS(M[i * m + j]);                                          \
                    }                                                                         \
                if (c == 0 || r == 0)                                                         \
                    continue;                                                                 \
                T f = 1, s = c + r;                                                           \
                while (c < r / 2) { c *= 2; r /= 2; f *= 2; }                                 \
                while (c >= r * 2) { c /= 2; r *= 2; f /= 2; }                                \
                if ((c + r) < (T)0.95 * s) {                                                  \
                    done = 0;                                                                 \
                    D[i] *= f;                                                                \
                    for (int j = 0; j < m; j++) {                                             \
                        M[i * m + j] /= f;                                                    \
                        M[j * m + i] *= f;                                                    \
                    }                                                                         \
                }                                                                             \
            }                                                                                 \
            if (done)                                                                         \
                break;                                                                        \
        }                                                                                     \
    }                                                                                         \
    static inline void truth_state##SUF(int n, const double *A, const double *b,              \
                                        const double *x0, double t, double *x)                \
    {                                                                                         \
        T M[NM * NM] = { 0 }, E[NM * NM], D[NM];                                              \
        int m = n + 1;                                                                        \
        for (int i = 0; i < n; i++) {                                                         \
            for (int j = 0; j < n; j++)                                                       \
                M[i * m + j] = A[i * n + j];                                                  \
            M[i * m + n] = b[i];                                                              \
        }                                                                                     \
        balance_##SUF(m, M, D);                                                               \
        expm_##SUF(m, M, t, E);                                                               \
        /* exp(M t) = D E D^-1 */                                                             \
        for (int i = 0; i < n; i++) {                                                         \
            T v = E[i * m + n] / D[n];                                                        \
            for (int j = 0; j < n; j++)                                                       \
                v += E[i * m + j] / D[j] * x0[j];                                             \
            x[i] = (double)(D[i] * v);                                                        \
        }                                                                                     \
    }

EXPM_DEFINE(long double, ld)
EXPM_DEFINE(expm_f128, q)
#define truth_state truth_stateld
#define truth_state_q truth_stateq

#endif
