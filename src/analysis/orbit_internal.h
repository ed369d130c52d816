/* orbit_internal.h — internal: the pieces of orbit.c that the continuations
 * (continuation.c, continuation2.c) build on. */
#ifndef SPURDYN_ANALYSIS_ORBIT_INTERNAL_H
#define SPURDYN_ANALYSIS_ORBIT_INTERNAL_H

#include <stddef.h>

#include "spurdyn/orbit.h"

/* The orbit options against the family; nonzero with one line in err. */
int sd_orbit_check_(const sd_family *f, const sd_orbit_options *o, char *err, size_t errlen);
/* Solves A x = b (A n x n row-major, destroyed) in place of b. */
int sd_orbit_solve_(double *A, double *b, size_t n);
double sd_orbit_inf_norm_(const double *v, size_t n);
/* det A (n x n row-major, kept) by LU; NaN when the decomposition fails. */
double sd_orbit_det_(const double *A, size_t n);
/* det(M + s I). */
double sd_orbit_det_shift_(const double *M, size_t n, double s);
/* The bordered system [J; row^T] b = -(G, s), J (N - 1) x N row-major. */
int sd_orbit_bordered_solve_(const double *J, const double *row, const double *G, double s, size_t N,
                             double *b);
/* The unit tangent of the curve with Jacobian J ((N - 1) x N): [J; tprev^T]
 * t = e_N, oriented along tprev. */
int sd_orbit_tangent_(const double *J, const double *tprev, size_t N, double *t);
/* The distance of the multiplier re + i im from where a bifurcation of
 * type puts it: +1 (fold), -1 (period doubling), else the unit circle
 * (a complex multiplier; INFINITY for a real one). */
double sd_orbit_critical_distance_(int type, double re, double im);
/* v (capacity *cap elements of size bytes) with room for n + 1: doubled,
 * from first; NULL (v untouched) when out of memory. */
void *sd_orbit_grow_(void *v, size_t *cap, size_t n, size_t size, size_t first);
/* orb's point data: p, period, dim, u and the residual |Pu - u|. */
void sd_orbit_set_point_(sd_orbit *orb, double p, int period, size_t n, const double *u, const double *Pu);
/* out: the orbit through the converged u at param (map, monodromy, trace,
 * multipliers); keeps out->iterations. */
int sd_orbit_complete_(const sd_family *f, const double *param, size_t ip, const double *u, const sd_orbit_options *o,
                       sd_orbit *out, char *err, size_t errlen);

/* sd_orbit_map; exact = 0 skips the re-integrations that refine the guard
 * approach (orb->approach then from the dense output, ~1e-7). */
int sd_orbit_map_(const sd_family *f, const double *param, const double *u, const sd_orbit_options *o, double *Pu,
                  double *M, sd_orbit *orb, int exact, char *err, size_t errlen);
/* Shooting by chord iterations with M0 - I (M0: the monodromy of a nearby
 * orbit; NULL: full Newton), falling back to Newton when they stall.
 * level 2: out is complete (sd_orbit_complete_); level 1: out has the
 * orbit's events and dense-output guard approach, and M0 in out->M (not the
 * orbit's own monodromy: for bisection on the event sequence only). */
int sd_orbit_shoot_chord_(const sd_family *f, const double *param, size_t ip, const double *u0, const double *M0,
                          const sd_orbit_options *o, int level, sd_orbit *out, char *err, size_t errlen);

#endif
