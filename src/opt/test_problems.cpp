// Analytic benchmark problems (see test_problems.hpp).
#include "flapir/opt/test_problems.hpp"

#include <cmath>
#include <numbers>

namespace flapir::opt {

namespace {

constexpr double kPi = std::numbers::pi;

class Analytic : public Problem {
 public:
  Analytic(std::string name, std::size_t n, double lo, double hi, std::size_t objectives,
           std::size_t constraints)
      : name_(std::move(name)), n_(n), lo_(n, lo), hi_(n, hi), m_(objectives), k_(constraints) {}
  std::size_t dimension() const override { return n_; }
  std::vector<double> lower_bounds() const override { return lo_; }
  std::vector<double> upper_bounds() const override { return hi_; }
  std::size_t objectives() const override { return m_; }
  std::size_t constraints() const override { return k_; }
  std::string name() const override { return name_; }
  Evaluation evaluate(const std::vector<double>& x) const override {
    Evaluation e;
    e.objectives.resize(m_);
    e.constraints.resize(k_);
    compute(x, e);
    return e;
  }

 protected:
  virtual void compute(const std::vector<double>& x, Evaluation& e) const = 0;
  std::string name_;
  std::size_t n_;
  std::vector<double> lo_, hi_;
  std::size_t m_, k_;
};

class Sphere final : public Analytic {
 public:
  explicit Sphere(std::size_t n) : Analytic("sphere", n, -5.12, 5.12, 1, 0) {}
  void compute(const std::vector<double>& x, Evaluation& e) const override {
    double s = 0.0;
    for (double v : x) s += v * v;
    e.objectives[0] = s;
  }
};

class Rosenbrock final : public Analytic {
 public:
  explicit Rosenbrock(std::size_t n) : Analytic("rosenbrock", n, -5.0, 10.0, 1, 0) {}
  void compute(const std::vector<double>& x, Evaluation& e) const override {
    double s = 0.0;
    for (std::size_t i = 0; i + 1 < x.size(); ++i)
      s += 100.0 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1.0 - x[i], 2);
    e.objectives[0] = s;
  }
};

class Rastrigin final : public Analytic {
 public:
  explicit Rastrigin(std::size_t n) : Analytic("rastrigin", n, -5.12, 5.12, 1, 0) {}
  void compute(const std::vector<double>& x, Evaluation& e) const override {
    double s = 10.0 * static_cast<double>(x.size());
    for (double v : x) s += v * v - 10.0 * std::cos(2.0 * kPi * v);
    e.objectives[0] = s;
  }
};

class Ackley final : public Analytic {
 public:
  explicit Ackley(std::size_t n) : Analytic("ackley", n, -32.768, 32.768, 1, 0) {}
  void compute(const std::vector<double>& x, Evaluation& e) const override {
    double sq = 0.0, cs = 0.0;
    for (double v : x) {
      sq += v * v;
      cs += std::cos(2.0 * kPi * v);
    }
    const double n = static_cast<double>(x.size());
    e.objectives[0] = -20.0 * std::exp(-0.2 * std::sqrt(sq / n)) - std::exp(cs / n) + 20.0 +
                      std::numbers::e;
  }
};

class Zdt final : public Analytic {
 public:
  Zdt(int variant, std::size_t n)
      : Analytic("zdt" + std::to_string(variant), n, 0.0, 1.0, 2, 0), variant_(variant) {}
  void compute(const std::vector<double>& x, Evaluation& e) const override {
    double s = 0.0;
    for (std::size_t i = 1; i < x.size(); ++i) s += x[i];
    const double g = 1.0 + 9.0 * s / static_cast<double>(x.size() - 1);
    const double f1 = x[0], r = f1 / g;
    double h = 0.0;
    switch (variant_) {
      case 1: h = 1.0 - std::sqrt(r); break;
      case 2: h = 1.0 - r * r; break;
      default: h = 1.0 - std::sqrt(r) - r * std::sin(10.0 * kPi * f1); break;
    }
    e.objectives[0] = f1;
    e.objectives[1] = g * h;
  }

 private:
  int variant_;
};

class Constr final : public Analytic {
 public:
  explicit Constr(std::size_t objectives)
      : Analytic(objectives == 1 ? "constr1" : "constr", 2, 0.0, 1.0, objectives, 2) {
    lo_ = {0.1, 0.0};
    hi_ = {1.0, 5.0};
  }
  void compute(const std::vector<double>& x, Evaluation& e) const override {
    e.objectives[0] = x[0];
    if (m_ > 1) e.objectives[1] = (1.0 + x[1]) / x[0];
    e.constraints[0] = 6.0 - (x[1] + 9.0 * x[0]);
    e.constraints[1] = 1.0 - (-x[1] + 9.0 * x[0]);
  }
};

}  // namespace

std::unique_ptr<Problem> make_test_problem(const std::string& name, std::size_t n) {
  if (n < 2) return nullptr;
  if (name == "sphere") return std::make_unique<Sphere>(n);
  if (name == "rosenbrock") return std::make_unique<Rosenbrock>(n);
  if (name == "rastrigin") return std::make_unique<Rastrigin>(n);
  if (name == "ackley") return std::make_unique<Ackley>(n);
  if (name == "zdt1") return std::make_unique<Zdt>(1, n);
  if (name == "zdt2") return std::make_unique<Zdt>(2, n);
  if (name == "zdt3") return std::make_unique<Zdt>(3, n);
  if (name == "constr") return std::make_unique<Constr>(2);
  if (name == "constr1") return std::make_unique<Constr>(1);
  return nullptr;
}

}  // namespace flapir::opt
