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

class BackwardDifferences {
 public:
  BackwardDifferences(int size, double h);
  // Appends the newest sample w(t + h); the derivatives then refer to t.
  void push(const Eigen::VectorXd& w_newest);
  bool primed() const { return count_ > 0; }
  void first_derivative_half(Eigen::VectorXd& out) const;  // Eq. 46 at t + h/2
  void first_derivative(Eigen::VectorXd& out) const;       // Eq. 47 at t
  void second_derivative(Eigen::VectorXd& out) const;      // Eq. 48 at t
  const Eigen::VectorXd& sample(int age) const;            // age 0 = w(t+h), 1 = w(t), ...

  struct State {  // the samples as they are in the ring
    std::array<Eigen::VectorXd, 7> ring;
    int head = 0;
    std::int64_t count = 0;
    bool operator==(const State&) const = default;
    template <class V, class S>
    static void fields(V& v, S& s) {
      v("ring", s.ring);
      v("head", s.head);
      v("count", s.count);
    }
  };
  State state() const { return {ring_, head_, count_}; }
  void set_state(const State& s);  // std::invalid_argument for another size

 private:
  double h_;
  std::array<Eigen::VectorXd, 7> ring_;
  int head_ = 0;  // index of the newest sample
  std::int64_t count_ = 0;
};

}  // namespace heliflex::rotor
