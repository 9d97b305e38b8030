// Analytic benchmark problems (see test_problems.hpp).
#include "flapir/opt/test_problems.hpp"

#include <cmath>
#include <algorithm>
#include <limits>
#include <numbers>

#include "flapir/opt/pareto.hpp"
#include "flapir/opt/random.hpp"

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

// Single-objective functions of z (minimum 0).
double sphere(const std::vector<double>& z) {
  double s = 0.0;
  for (double v : z) s += v * v;
  return s;
}

double ellipsoid(const std::vector<double>& z) {  // condition number 1e6
  const double n = static_cast<double>(z.size());
  double s = 0.0;
  for (std::size_t i = 0; i < z.size(); ++i)
    s += std::pow(1e6, static_cast<double>(i) / (n - 1.0)) * z[i] * z[i];
  return s;
}

double rosenbrock(const std::vector<double>& z) {
  double s = 0.0;
  for (std::size_t i = 0; i + 1 < z.size(); ++i)
    s += 100.0 * std::pow(z[i + 1] - z[i] * z[i], 2) + std::pow(1.0 - z[i], 2);
  return s;
}

double rastrigin(const std::vector<double>& z) {
  double s = 10.0 * static_cast<double>(z.size());
  for (double v : z) s += v * v - 10.0 * std::cos(2.0 * kPi * v);
  return s;
}

double ackley(const std::vector<double>& z) {
  double sq = 0.0, cs = 0.0;
  for (double v : z) {
    sq += v * v;
    cs += std::cos(2.0 * kPi * v);
  }
  const double n = static_cast<double>(z.size());
  return -20.0 * std::exp(-0.2 * std::sqrt(sq / n)) - std::exp(cs / n) + 20.0 + std::numbers::e;
}

double griewank(const std::vector<double>& z) {
  double s = 0.0, p = 1.0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    s += z[i] * z[i] / 4000.0;
    p *= std::cos(z[i] / std::sqrt(static_cast<double>(i + 1)));
  }
  return s - p + 1.0;
}

double schwefel(const std::vector<double>& z) {
  double s = 418.98288727243369 * static_cast<double>(z.size());
  for (double v : z) s -= v * std::sin(std::sqrt(std::abs(v)));
  return std::max(s, 0.0);  // the constant is rounded: -1e-11 at the optimum otherwise
}

double levy(const std::vector<double>& z) {
  const auto w = [&](std::size_t i) { return 1.0 + (z[i] - 1.0) / 4.0; };
  const std::size_t n = z.size();
  double s = std::pow(std::sin(kPi * w(0)), 2);
  for (std::size_t i = 0; i + 1 < n; ++i)
    s += std::pow(w(i) - 1.0, 2) * (1.0 + 10.0 * std::pow(std::sin(kPi * w(i) + 1.0), 2));
  s += std::pow(w(n - 1) - 1.0, 2) * (1.0 + std::pow(std::sin(2.0 * kPi * w(n - 1)), 2));
  return s;
}

double zakharov(const std::vector<double>& z) {
  double s1 = 0.0, s2 = 0.0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    s1 += z[i] * z[i];
    s2 += 0.5 * static_cast<double>(i + 1) * z[i];
  }
  return s1 + s2 * s2 + std::pow(s2, 4);
}

// A fixed orthogonal matrix (Gram-Schmidt on Gaussian columns from a seeded stream) and a
// shift inside 80 % of the box: the same for a given dimension on every run.
struct Rotation {
  std::vector<std::vector<double>> rows;
  std::vector<double> shift;
  Rotation(std::size_t n, double bound) : rows(n, std::vector<double>(n)), shift(n) {
    Random rng(20140917, n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      for (double& v : rows[i]) v = rng.normal();
      for (std::size_t k = 0; k < i; ++k) {
        double dot = 0.0;
        for (std::size_t j = 0; j < n; ++j) dot += rows[i][j] * rows[k][j];
        for (std::size_t j = 0; j < n; ++j) rows[i][j] -= dot * rows[k][j];
      }
      double norm = 0.0;
      for (double v : rows[i]) norm += v * v;
      for (double& v : rows[i]) v /= std::sqrt(norm);
    }
    for (double& o : shift) o = rng.uniform(-0.8 * bound, 0.8 * bound);
  }
};

class Scalar final : public Analytic {
 public:
  using Function = double (*)(const std::vector<double>&);
  // f(x) on [lo, hi]^n, or f(R (x - o)) when `rotated` (R, o from Rotation(n, hi)).
  Scalar(std::string name, std::size_t n, double lo, double hi, Function f, bool rotated)
      : Analytic(std::move(name), n, lo, hi, 1, 0), f_(f) {
    if (rotated) rotation_ = std::make_shared<const Rotation>(n, hi);
  }
  void compute(const std::vector<double>& x, Evaluation& e) const override {
    if (!rotation_) {
      e.objectives[0] = f_(x);
      return;
    }
    std::vector<double> z(x.size(), 0.0);
    for (std::size_t i = 0; i < x.size(); ++i)
      for (std::size_t j = 0; j < x.size(); ++j)
        z[i] += rotation_->rows[i][j] * (x[j] - rotation_->shift[j]);
    e.objectives[0] = f_(z);
  }
 private:
  Function f_;
  std::shared_ptr<const Rotation> rotation_;
};

// The single-objective problems: name, function, box, rotation, and where the unrotated
// function is 0 (every coordinate; rotated ones: at the shift).
struct ScalarProblem {
  const char* name;
  Scalar::Function f;
  double lo, hi;
  bool rotated;
  double minimiser;
};
constexpr ScalarProblem kScalarProblems[] = {
    {"sphere", sphere, -5.12, 5.12, false, 0.0},
    {"ellipsoid", ellipsoid, -5.12, 5.12, false, 0.0},
    {"rosenbrock", rosenbrock, -5.0, 10.0, false, 1.0},
    {"rastrigin", rastrigin, -5.12, 5.12, false, 0.0},
    {"ackley", ackley, -32.768, 32.768, false, 0.0},
    {"griewank", griewank, -600.0, 600.0, false, 0.0},
    {"schwefel", schwefel, -500.0, 500.0, false, 420.96874635998202},
    {"levy", levy, -10.0, 10.0, false, 1.0},
    {"zakharov", zakharov, -5.0, 10.0, false, 0.0},
    {"rotated_ellipsoid", ellipsoid, -5.12, 5.12, true, 0.0},
    {"rotated_rastrigin", rastrigin, -5.12, 5.12, true, 0.0},
    {"rotated_ackley", ackley, -32.768, 32.768, true, 0.0},
};

const ScalarProblem* find_scalar(const std::string& name) {
  for (const ScalarProblem& p : kScalarProblems)
    if (name == p.name) return &p;
  return nullptr;
}

class Zdt final : public Analytic {
 public:
  Zdt(int variant, std::size_t n)
      : Analytic("zdt" + std::to_string(variant), n, variant == 4 ? -5.0 : 0.0,
                 variant == 4 ? 5.0 : 1.0, 2, 0),
        variant_(variant) {
    lo_[0] = 0.0;
    hi_[0] = 1.0;
  }
  void compute(const std::vector<double>& x, Evaluation& e) const override {
    const double tail = static_cast<double>(x.size() - 1);
    double s = 0.0;
    for (std::size_t i = 1; i < x.size(); ++i)
      s += variant_ == 4 ? x[i] * x[i] - 10.0 * std::cos(4.0 * kPi * x[i]) : x[i];
    const double g = variant_ == 4   ? 1.0 + 10.0 * tail + s
                     : variant_ == 6 ? 1.0 + 9.0 * std::pow(s / tail, 0.25)
                                     : 1.0 + 9.0 * s / tail;
    const double f1 = variant_ == 6 ? 1.0 - std::exp(-4.0 * x[0]) * std::pow(std::sin(6.0 * kPi * x[0]), 6)
                                    : x[0];
    const double r = f1 / g;
    double h = 0.0;
    switch (variant_) {
      case 2:
      case 6: h = 1.0 - r * r; break;
      case 3: h = 1.0 - std::sqrt(r) - r * std::sin(10.0 * kPi * f1); break;
      default: h = 1.0 - std::sqrt(r); break;  // 1, 4
    }
    e.objectives[0] = f1;
    e.objectives[1] = g * h;
  }

 private:
  int variant_;
};

// DTLZ2 with three objectives [3]: x_1, x_2 place the point on the front, the rest give
// g = sum (x_i - 0.5)^2, and f = (1 + g) (cos a cos b, cos a sin b, sin a), a = x_1 pi / 2,
// b = x_2 pi / 2: the front (g = 0) is the unit sphere's positive octant.
class Dtlz2 final : public Analytic {
 public:
  explicit Dtlz2(std::size_t n) : Analytic("dtlz2", n, 0.0, 1.0, 3, 0) {}
  void compute(const std::vector<double>& x, Evaluation& e) const override {
    double g = 0.0;
    for (std::size_t i = 2; i < x.size(); ++i) g += (x[i] - 0.5) * (x[i] - 0.5);
    const double a = 0.5 * kPi * x[0], b = 0.5 * kPi * x[1];
    e.objectives[0] = (1.0 + g) * std::cos(a) * std::cos(b);
    e.objectives[1] = (1.0 + g) * std::cos(a) * std::sin(b);
    e.objectives[2] = (1.0 + g) * std::sin(a);
  }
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
  if (const ScalarProblem* p = find_scalar(name))
    return std::make_unique<Scalar>(name, n, p->lo, p->hi, p->f, p->rotated);
  for (const int variant : {1, 2, 3, 4, 6})
    if (name == "zdt" + std::to_string(variant)) return std::make_unique<Zdt>(variant, n);
  if (name == "dtlz2") return n >= 3 ? std::make_unique<Dtlz2>(n) : nullptr;
  if (name == "constr") return std::make_unique<Constr>(2);
  if (name == "constr1") return std::make_unique<Constr>(1);
  return nullptr;
}

std::vector<double> test_problem_minimiser(const std::string& name, std::size_t n) {
  const ScalarProblem* p = find_scalar(name);
  if (!p) return {};
  return p->rotated ? Rotation(n, p->hi).shift : std::vector<double>(n, p->minimiser);
}

double true_front_hypervolume(const std::string& name, double reference) {
  if (name == "dtlz2") return std::pow(reference, 3) - kPi / 6.0;
  if (name.rfind("zdt", 0) != 0) return std::numeric_limits<double>::quiet_NaN();
  const std::unique_ptr<Problem> p = make_test_problem(name, 2);
  if (!p) return std::numeric_limits<double>::quiet_NaN();
  std::vector<std::vector<double>> front;
  for (int i = 0; i <= 10000; ++i) front.push_back(p->evaluate({i / 10000.0, 0.0}).objectives);
  return hypervolume(front, {reference, reference});  // ignores ZDT3's dominated samples
}

std::vector<std::string> single_objective_test_problems() {
  std::vector<std::string> names;
  for (const ScalarProblem& p : kScalarProblems) names.emplace_back(p.name);
  return names;
}

}  // namespace flapir::opt
