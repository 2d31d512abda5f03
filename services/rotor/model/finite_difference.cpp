#include "heliflex/rotor/finite_difference.hpp"

#include <stdexcept>

namespace heliflex::rotor {

BackwardDifferences::BackwardDifferences(int size, double h) : h_(h) {
  for (auto& v : ring_) v = Eigen::VectorXd::Zero(size);
}

void BackwardDifferences::set_state(const State& s) {
  bool ok = s.head >= 0 && s.head < 7 && s.count >= 0;
  for (std::size_t i = 0; i < ring_.size(); ++i) ok = ok && s.ring[i].size() == ring_[i].size();
  if (!ok) throw std::invalid_argument("BackwardDifferences::set_state: state of another size");
  ring_ = s.ring;
  head_ = s.head;
  count_ = s.count;
}

void BackwardDifferences::push(const Eigen::VectorXd& w) {
  if (count_ == 0) {
    for (auto& v : ring_) v = w;
  } else {
    head_ = (head_ + 1) % 7;
    ring_[static_cast<std::size_t>(head_)] = w;
  }
  ++count_;
}

const Eigen::VectorXd& BackwardDifferences::sample(int age) const {
  return ring_[static_cast<std::size_t>((head_ - age + 7) % 7)];
}

void BackwardDifferences::first_derivative_half(Eigen::VectorXd& out) const {
  out = (3 * sample(0) - sample(1) - 3 * sample(2) + sample(3)) / (4 * h_);
}

void BackwardDifferences::first_derivative(Eigen::VectorXd& out) const {
  out = (3 * sample(0) + 2 * sample(1) - 4 * sample(2) - 2 * sample(3) + sample(4)) / (8 * h_);
}

void BackwardDifferences::second_derivative(Eigen::VectorXd& out) const {
  out = (9 * sample(0) - 6 * sample(1) - 17 * sample(2) + 12 * sample(3) + 7 * sample(4) -
         6 * sample(5) + sample(6)) /
        (16 * h_ * h_);
}

}  // namespace heliflex::rotor
