// Time derivatives of the elastic blade motion by the second-order backward-difference schemes
// of Goulos et al. (2014), Eqs. 46-48 (after Bhagwat & Leishman), applied to a vector of
// generalized coordinates (the elastic displacements are linear in them, so the derivatives of
// w_flap, w_lag and theta_torsion follow by the mode shapes).
//
//   Eq. 46  w_dot(t + h/2) = [3 w(t+h) - w(t) - 3 w(t-h) + w(t-2h)] / (4h)
//   Eq. 47  w_dot(t)       = [3 w(t+h) + 2 w(t) - 4 w(t-h) - 2 w(t-2h) + w(t-3h)] / (8h)
//   Eq. 48  w_ddot(t)      = [3 w_dot(t+h/2) - w_dot(t-h/2) - 3 w_dot(t-3h/2) + w_dot(t-5h/2)] /
//   (4h)
//           with Eq. 46 inside:  [9 w(t+h) - 6 w(t) - 17 w(t-h) + 12 w(t-2h) + 7 w(t-3h)
//                                 - 6 w(t-4h) + w(t-5h)] / (16 h^2)
//
// The derivatives at t need w(t + h). Before seven samples exist, the history is filled with
// the first sample (the blade starts from rest), as the paper's march from an undisturbed state.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstdint>

namespace heliflex::rotor {

// The step `h` is its parameter, the samples (`State`, a value) its only carried data; the
// static functions are the same operations on a state held elsewhere (ElasticRotor::State).
class BackwardDifferences {
 public:
  struct State {  // the samples as they are in the ring
    std::array<Eigen::VectorXd, 7> ring;
    int head = 0;  // index of the newest sample
    std::int64_t count = 0;
    bool operator==(const State&) const = default;
    template <class V, class S>
    static void fields(V& v, S& s) {
      v("ring", s.ring);
      v("head", s.head);
      v("count", s.count);
    }
  };

  BackwardDifferences(int size, double h);
  // Appends the newest sample w(t + h); the derivatives then refer to t.
  void push(const Eigen::VectorXd& w_newest) { push(s_, w_newest); }
  bool primed() const { return s_.count > 0; }
  void first_derivative_half(Eigen::VectorXd& out) const;  // Eq. 46 at t + h/2
  void first_derivative(Eigen::VectorXd& out) const { first_derivative(s_, h_, out); }    // Eq. 47
  void second_derivative(Eigen::VectorXd& out) const { second_derivative(s_, h_, out); }  // 48
  const Eigen::VectorXd& sample(int age) const { return sample(s_, age); }  // 0 = w(t+h), ...

  static void push(State& s, const Eigen::VectorXd& w_newest);
  static const Eigen::VectorXd& sample(const State& s, int age);
  static void first_derivative(const State& s, double h, Eigen::VectorXd& out);   // Eq. 47 at t
  static void second_derivative(const State& s, double h, Eigen::VectorXd& out);  // Eq. 48 at t

  const State& state() const { return s_; }
  void set_state(const State& s);  // std::invalid_argument for another size
  // Whether `s` is a state of differences of vectors of `size` values.
  static bool fits(const State& s, Eigen::Index size);

 private:
  double h_;
  State s_;
};

}  // namespace heliflex::rotor
