// Response of the blade modes to their generalized forcing by the convolution (Duhamel)
// integral, Goulos et al. (2014) p. 9: "fifth-order-accurate numerical evaluation scheme of the
// convolution integral". The paper gives no formula; this is the standard construction:
//
//   q'' + 2 zeta w q' + w^2 q = Q(t)            (mass-normalised mode, optional damping zeta)
//   [q, q'](t+h) = Phi(h) [q, q'](t) + int_0^h g(h - s) Q(t + s) ds
//
// with the exact homogeneous transition Phi and impulse response g, and Q over the step taken as
// the quartic through the forcing at t, t-h, ..., t-4h (only values already known when the
// rotor advances from t to t+h). The local error of the integral is O(h^6), hence fifth order
// globally. The weights are integrated once per mode by 24-point Gauss-Legendre quadrature.
// Before five forcing samples exist the polynomial uses those available (lower order start).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <vector>

namespace heliflex::rotor {

// Its parts as STYLE.md's model/data split has them: the parameters (`Params`, fixed once built:
// the step, the modes and the integration weights), the state (`State`, a value: all that carries
// from one step to the next) and the scratch of a step (`Scratch`). advance() is the pure step
// of the state by the parameters; the class holds one of each for the stateful API.
class ModalResponse {
 public:
  struct Params {
    double h = 0;
    Eigen::VectorXd omega, zeta;
    // Transition coefficients per mode: q+ = a q + b qd, qd+ = c q + d qd.
    Eigen::VectorXd a, b, c, d;
    // Forcing weights [order][node] per mode, for displacement and velocity.
    std::array<std::array<Eigen::VectorXd, 5>, 5> wq, wv;
  };
  // What carries from one step to the next: the modal state and the forcing history (its ring
  // as it is, so that a restored response sums the same terms in the same order).
  struct State {
    Eigen::VectorXd q, q_dot;
    std::array<Eigen::VectorXd, 5> history;  // Q(t), Q(t-h), ... from `head` backwards
    int head = 0, count = 0;
    bool operator==(const State&) const = default;
    template <class V, class S>
    static void fields(V& v, S& s) {
      v("q", s.q);
      v("q_dot", s.q_dot);
      v("history", s.history);
      v("head", s.head);
      v("count", s.count);
    }
  };
  struct Scratch {
    Eigen::VectorXd q, q_dot;  // the next state, before it is swapped in
  };

  // omega: natural frequency of each mode (rad/s, >= 0), zeta: modal damping ratio (< 1).
  ModalResponse(const Eigen::VectorXd& omega, const Eigen::VectorXd& zeta, double h);
  int size() const { return static_cast<int>(p_.omega.size()); }
  // Sets q and q' and forgets the forcing history (a test fixture's start).
  void reset(const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot) { reset(s_, q, q_dot); }
  static void reset(State& s, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot);
  // Supplies forcing known from before the restart: past[0] = Q(t - h), past[1] = Q(t - 2h), ...
  // (at most 4 used), so that the first steps are as accurate as the later ones.
  void prime_history(const std::vector<Eigen::VectorXd>& past);
  // Advances t -> t + h with forcing Q(t) (generalized force per unit generalized mass).
  void advance(const Eigen::VectorXd& forcing) { advance(p_, s_, w_, forcing); }
  // The step itself: `s` from t to t + h under the forcing Q(t), with `p`'s parameters (`w`
  // sized by a response of the same parameters; no allocation).
  static void advance(const Params& p, State& s, Scratch& w, const Eigen::VectorXd& forcing);
  const Eigen::VectorXd& q() const { return s_.q; }
  const Eigen::VectorXd& q_dot() const { return s_.q_dot; }
  const Params& params() const { return p_; }

  const State& state() const { return s_; }
  // Sizes must be this response's (std::invalid_argument otherwise).
  void set_state(const State& s);
  // Whether `s` is a state of a response of n modes.
  static bool fits(const State& s, Eigen::Index n);

 private:
  Params p_;  // not changed after construction
  State s_;
  Scratch w_;
};

}  // namespace heliflex::rotor
