#include "heliflex/rotor/finite_difference.hpp"

#include <stdexcept>

namespace heliflex::rotor {

BackwardDifferences::BackwardDifferences(int size, double h) : h_(h) {
  for (auto& v : s_.ring) v = Eigen::VectorXd::Zero(size);
}

bool BackwardDifferences::fits(const State& s, Eigen::Index size) {
  bool ok = s.head >= 0 && s.head < 7 && s.count >= 0;
  for (const auto& v : s.ring) ok = ok && v.size() == size;
  return ok;
}

void BackwardDifferences::set_state(const State& s) {
  if (!fits(s, s_.ring[0].size()))
    throw std::invalid_argument("BackwardDifferences::set_state: state of another size");
  s_ = s;
}

void BackwardDifferences::push(State& s, const Eigen::VectorXd& w) {
  if (s.count == 0) {
    for (auto& v : s.ring) v = w;
  } else {
    s.head = (s.head + 1) % 7;
    s.ring[static_cast<std::size_t>(s.head)] = w;
  }
  ++s.count;
}

const Eigen::VectorXd& BackwardDifferences::sample(const State& s, int age) {
  return s.ring[static_cast<std::size_t>((s.head - age + 7) % 7)];
}

void BackwardDifferences::first_derivative_half(Eigen::VectorXd& out) const {
  out = (3 * sample(0) - sample(1) - 3 * sample(2) + sample(3)) / (4 * h_);
}

void BackwardDifferences::first_derivative(const State& s, double h, Eigen::VectorXd& out) {
  out = (3 * sample(s, 0) + 2 * sample(s, 1) - 4 * sample(s, 2) - 2 * sample(s, 3) + sample(s, 4)) /
        (8 * h);
}

void BackwardDifferences::second_derivative(const State& s, double h, Eigen::VectorXd& out) {
  out = (9 * sample(s, 0) - 6 * sample(s, 1) - 17 * sample(s, 2) + 12 * sample(s, 3) +
         7 * sample(s, 4) - 6 * sample(s, 5) + sample(s, 6)) /
        (16 * h * h);
}

}  // namespace heliflex::rotor
