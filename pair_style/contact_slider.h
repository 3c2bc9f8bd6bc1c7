/* -*- c++ -*- ----------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)

   The spring-dashpot-slider of the paper's Eqs. 4-5 on a displacement of D
   components: F = -k h - gamma v, capped at |F| <= cap (Eq. 5). It is the
   tangential law of a grain contact (D = 2, pair gran/hooke/disk) and of a
   wall contact (D = 1, fix wall/biaxial), and the rolling law (D = 3, fix
   rolling/resistance, cap mu |F_n|, as LAMMPS's `rolling sds`).

   Once the force is capped, the spring is reset by a slip rule: LAMMPS's
   gives the capped force with the dashpot, h = -(F + gamma v) / k, so the
   spring keeps the dashpot's share; the paper's (Sec. 2.4) gives it to the
   spring alone, h = -F / k. Steady sliding is the same under both; when the
   sliding stops, LAMMPS's force drops by gamma v, the paper's does not.
------------------------------------------------------------------------- */

#ifndef LMP_GRANACOUSTICS_CONTACT_SLIDER_H
#define LMP_GRANACOUSTICS_CONTACT_SLIDER_H

#include <cmath>
#include <cstring>

namespace LAMMPS_NS {
namespace ContactSlider {

  enum class SlipRule { LAMMPS, PAPER };

  // the keyword value of a slip rule (`slip lammps|paper`); false if it names none
  inline bool parse_slip_rule(const char *word, SlipRule &rule)
  {
    if (strcmp(word, "lammps") == 0)
      rule = SlipRule::LAMMPS;
    else if (strcmp(word, "paper") == 0)
      rule = SlipRule::PAPER;
    else
      return false;
    return true;
  }

  inline const char *slip_rule_name(SlipRule rule)
  {
    return rule == SlipRule::PAPER ? "paper" : "lammps";
  }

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

  // the spring of a contact sliding with the capped force f (LAMMPS's: with the dashpot;
  // the paper's: alone)
  template <int D> inline void slip(double *h, const double *f, const double *v, double k, double gamma, SlipRule rule)
  {
    const double share = rule == SlipRule::LAMMPS ? gamma : 0.0;
    for (int c = 0; c < D; c++) h[c] = -(f[c] + share * v[c]) / k;
  }

  // f = -k h - gamma v capped at `cap` (Eqs. 4-5). A contact without a spring whose
  // dashpot alone exceeds the cap carries no force (a new contact, as in LAMMPS); with
  // `reset` a capped contact slips by `rule` (without a spring, k = 0, the dashpot alone acts)
  template <int D>
  inline void force(double *h, const double *v, double k, double gamma, double cap, bool reset, SlipRule rule,
                    double *f)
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
    if (reset && k > 0.0) slip<D>(h, f, v, k, gamma, rule);
  }

}    // namespace ContactSlider
}    // namespace LAMMPS_NS

#endif
