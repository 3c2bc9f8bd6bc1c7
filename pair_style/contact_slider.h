/* -*- c++ -*- ----------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)

   The spring-dashpot-slider of the paper's Eqs. 4-5 on a displacement of D
   components: F = -k h - gamma v, capped at |F| <= cap (Eq. 5). It is the
   tangential law of a grain contact (D = 2, pair gran/hooke/disk) and of a
   wall contact (D = 1, fix wall/biaxial), and the rolling law (D = 3, fix
   rolling/resistance, cap mu |F_n|, as LAMMPS's `rolling sds`).

   The slip rule is LAMMPS's: once the force is capped, the spring is reset
   to the length that gives the capped force together with the dashpot,
   h = -(F + gamma v) / k, so the spring keeps the dashpot's share.
------------------------------------------------------------------------- */

#ifndef LMP_GRANACOUSTICS_CONTACT_SLIDER_H
#define LMP_GRANACOUSTICS_CONTACT_SLIDER_H

#include <cmath>

namespace LAMMPS_NS {
namespace ContactSlider {

  // LAMMPS's granular models turn a spring into the tangent plane above this
  constexpr double FRAME_EPSILON = 1.0e-10;

  template <int D> inline double dot(const double *a, const double *b)
  {
    double sum = 0.0;
    for (int c = 0; c < D; c++) sum += a[c] * b[c];
    return sum;
  }

  // turn h into the plane normal to the unit vector n, keeping its length, when its
  // normal part matters (k |h.n| > FRAME_EPSILON cap), as LAMMPS's granular models do
  template <int D> inline void turn_into_plane(double *h, const double *n, double k, double cap)
  {
    const double along = dot<D>(h, n);
    if (std::fabs(along) * k <= FRAME_EPSILON * cap) return;
    const double length = std::sqrt(dot<D>(h, h));
    for (int c = 0; c < D; c++) h[c] -= along * n[c];
    const double projected = std::sqrt(dot<D>(h, h));
    const double scale = (projected > 0.0) ? length / projected : 0.0;
    for (int c = 0; c < D; c++) h[c] *= scale;
  }

  // the slip rule (LAMMPS's): the spring that, with the dashpot, gives the capped force f
  template <int D> inline void slip(double *h, const double *f, const double *v, double k, double gamma)
  {
    for (int c = 0; c < D; c++) h[c] = -(f[c] + gamma * v[c]) / k;
  }

  // f = -k h - gamma v capped at `cap` (Eqs. 4-5). A contact without a spring whose
  // dashpot alone exceeds the cap carries no force (a new contact, as in LAMMPS); with
  // `reset` a capped contact slips (without a spring, k = 0, the dashpot alone acts)
  template <int D>
  inline void force(double *h, const double *v, double k, double gamma, double cap, bool reset, double *f)
  {
    for (int c = 0; c < D; c++) f[c] = -k * h[c] - gamma * v[c];
    const double magnitude = std::sqrt(dot<D>(f, f));
    if (magnitude <= cap) return;
    bool spring = false;
    for (int c = 0; c < D; c++) spring = spring || h[c] != 0.0;
    if (!spring) {
      for (int c = 0; c < D; c++) f[c] = 0.0;
      return;
    }
    const double scale = cap / magnitude;
    for (int c = 0; c < D; c++) f[c] *= scale;
    if (reset && k > 0.0) slip<D>(h, f, v, k, gamma);
  }

}    // namespace ContactSlider
}    // namespace LAMMPS_NS

#endif
