/* -*- c++ -*- ----------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)

   The spring-dashpot-slider of the paper's Eqs. 4-5 on a displacement of D
   components: F = -k h - gamma v, capped at |F| <= cap (Eq. 5). It is the
   tangential law of a grain contact (D = 2, pair gran/hooke/disk) and of a
   wall contact (D = 1, fix wall/biaxial), and the rolling law (cap mu |F_n|,
   as LAMMPS's `rolling sds`: D = 1 along the tangent in pair gran/hooke/disk,
   D = 3 in fix rolling/resistance).

   Once the force is capped, the spring is reset by a slip rule: LAMMPS's
   gives the capped force with the dashpot, h = -(F + gamma v) / k, so the
   spring keeps the dashpot's share; the paper's (Sec. 2.4) gives it to the
   spring alone, h = -F / k. Steady sliding is the same under both; when the
   sliding stops, LAMMPS's force drops by gamma v, the paper's does not.

   The paper's slip-activation law (Sec. 5.2, Eq. 13) replaces the cap by a
   relaxation over a time tau: dh/dt = v - Theta(|h| - hc) (|h| - hc) h/|h| / tau,
   hc = cap / k, F = -k h - gamma dh/dt.
------------------------------------------------------------------------- */

#ifndef LMP_GRANACOUSTICS_CONTACT_SLIDER_H
#define LMP_GRANACOUSTICS_CONTACT_SLIDER_H

#include <cmath>
#include <cstring>

namespace LAMMPS_NS {
namespace ContactSlider {

  enum class SlipRule { LAMMPS, PAPER, ACTIVATION };

  // a slip rule and, for ACTIVATION, its time tau (Eq. 13)
  struct SlipLaw {
    SlipRule rule = SlipRule::LAMMPS;
    double time = 0.0;
  };

  // the value of keyword `slip` (lammps, paper or activation); false if it names none
  inline bool parse_slip_rule(const char *word, SlipRule &rule)
  {
    if (strcmp(word, "lammps") == 0)
      rule = SlipRule::LAMMPS;
    else if (strcmp(word, "paper") == 0)
      rule = SlipRule::PAPER;
    else if (strcmp(word, "activation") == 0)
      rule = SlipRule::ACTIVATION;
    else
      return false;
    return true;
  }

  // what is wrong with a slip law and a spring stiffness k, or nullptr
  inline const char *slip_law_problem(const SlipLaw &law, double k)
  {
    if (law.rule == SlipRule::ACTIVATION && !(law.time > 0.0 && k > 0.0))
      return "slip activation requires slip_time > 0 and a spring (stiffness > 0)";
    if (law.rule != SlipRule::ACTIVATION && law.time != 0.0) return "slip_time acts only with slip activation";
    return nullptr;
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

  // in the plane (D = 2) the tangent plane is the line along t = (-n_y, n_x): the turned
  // spring is +-|h| t, what the projection and rescaling above give, without dividing;
  // written as selects, so that a loop over contacts vectorises
  template <> inline void turn_into_plane<2>(double *h, const double *n, double k, double cap)
  {
    const double along = dot<2>(h, n);
    const bool turn = std::fabs(along) * k > FRAME_EPSILON * cap;
    const double across = n[0] * h[1] - n[1] * h[0];    // h . t
    const double length = std::sqrt(dot<2>(h, h));
    const double signed_length = across > 0.0 ? length : across < 0.0 ? -length : 0.0;
    h[0] = turn ? -signed_length * n[1] : h[0];
    h[1] = turn ? signed_length * n[0] : h[1];
  }

  // f = -k h - gamma v capped at `cap` (Eqs. 4-5). A contact without a spring whose
  // dashpot alone exceeds the cap carries no force (a new contact, as in LAMMPS); with
  // `reset` a capped contact slips by `rule` (without a spring, k = 0, the dashpot alone
  // acts). Selects, not branches: a loop over contacts vectorises
  template <int D>
  inline void force(double *h, const double *v, double k, double gamma, double cap, bool reset, SlipRule rule,
                    double *f)
  {
    for (int c = 0; c < D; c++) f[c] = -k * h[c] - gamma * v[c];
    const double squared = dot<D>(f, f);
    const bool capped = squared > cap * cap;
    bool spring = false;
    for (int c = 0; c < D; c++) spring = spring | (h[c] != 0.0);
    // in one dimension the magnitude is |f|, what the root of its square gives, without the root
    const double magnitude = D == 1 ? std::fabs(f[0]) : std::sqrt(squared);
    const double scale = capped ? (spring ? cap / magnitude : 0.0) : 1.0;
    for (int c = 0; c < D; c++) f[c] *= scale;
    if (!(reset && k > 0.0)) return;
    // the spring of a sliding contact: LAMMPS's keeps the dashpot's share, the paper's not
    const double share = rule == SlipRule::LAMMPS ? gamma : 0.0;
    const bool slips = capped && spring;
    for (int c = 0; c < D; c++) {
      const double slipped = -(f[c] + share * v[c]) / k;
      h[c] = slips ? slipped : h[c];
    }
  }

  // Eq. 13's rate of h at h itself (where the springs do not advance: set-up, single())
  template <int D> inline void activation_rate(const double *h, const double *v, double hc, double tau, double *rate)
  {
    const double length = std::sqrt(dot<D>(h, h));
    const double relaxing = length > hc ? (length - hc) / (length * tau) : 0.0;
    for (int c = 0; c < D; c++) rate[c] = v[c] - relaxing * h[c];
  }

  // the factor one step dt of Eq. 13 scales the advanced spring by, from its length before
  // (|h|) and after the advance (|h + v dt|): the length beyond hc, e, follows
  // de/dt = r - e/tau (r the drive along h) exactly, from when it reaches hc and until it
  // falls back to it, so any tau/dt is stable: tau << dt gives |h| = hc while sliding (the
  // paper's rule), tau >> dt the resolved relaxation, and steady sliding e = r tau; 1 while
  // the spring stays within hc
  inline double activation_scale(double before, double after, double hc, double tau, double dt)
  {
    if (!((after > hc || before > hc) && after > 0.0)) return 1.0;
    const double drive = (after - before) / dt;
    double sliding = dt, excess = before - hc;
    if (excess < 0.0) {
      // it reaches hc within the step
      sliding = dt * (after - hc) / (after - before);
      excess = 0.0;
    }
    const double decay = std::exp(-sliding / tau);
    double relaxed = excess * decay + drive * tau * (1.0 - decay);
    if (relaxed < 0.0) {
      // unloaded (drive < 0): back at hc after stuck_at, stuck from then on
      const double stuck_at = tau * std::log((excess - drive * tau) / (-drive * tau));
      relaxed = drive * (sliding - stuck_at);
    }
    return (hc + relaxed) / after;
  }

  // one step dt of Eq. 13 from h driven by v (constant over the step); rate: the step's
  // mean dh/dt, what the dashpot sees
  template <int D>
  inline void activation_step(double *h, const double *v, double hc, double tau, double dt, double *rate)
  {
    double start[D];
    for (int c = 0; c < D; c++) {
      start[c] = h[c];
      h[c] += v[c] * dt;
    }
    const double scale = activation_scale(std::sqrt(dot<D>(start, start)), std::sqrt(dot<D>(h, h)), hc, tau, dt);
    for (int c = 0; c < D; c++) {
      h[c] *= scale;
      rate[c] = (h[c] - start[c]) / dt;
    }
  }

  // the force of a contact from its spring h under a capping rule (LAMMPS's or the paper's);
  // with `advance` h advances over dt (after any turn into the tangent plane) and slips at
  // the cap, without it (a set-up, a look at the contact) h stays as it is
  template <int D>
  inline void capped_spring_force(double *h, const double *v, double k, double gamma, double cap, double dt,
                                  bool advance, SlipRule rule, double *f)
  {
    for (int c = 0; c < D; c++) h[c] = advance ? h[c] + v[c] * dt : h[c];
    force<D>(h, v, k, gamma, cap, advance, rule, f);
  }

  // the force of a contact from its spring h under `law`; with `advance` h advances over dt
  // (after any turn into the tangent plane) and slips or relaxes, without it h stays
  template <int D>
  inline void spring_force(double *h, const double *v, double k, double gamma, double cap, double dt, bool advance,
                           const SlipLaw &law, double *f)
  {
    if (law.rule != SlipRule::ACTIVATION) {
      capped_spring_force<D>(h, v, k, gamma, cap, dt, advance, law.rule, f);
      return;
    }
    double rate[D];
    if (advance)
      activation_step<D>(h, v, cap / k, law.time, dt, rate);
    else
      activation_rate<D>(h, v, cap / k, law.time, rate);
    for (int c = 0; c < D; c++) f[c] = -k * h[c] - gamma * rate[c];
  }

}    // namespace ContactSlider
}    // namespace LAMMPS_NS

#endif
