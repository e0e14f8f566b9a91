#include "vdrrRealismScore.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace vdrr
{

namespace
{

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

/** ROC AUC of scores where positives should score higher: P(positive > negative) + ½P(tie). */
double
Auc(const std::vector<double> & negatives, const std::vector<double> & positives)
{
  double wins = 0;
  for (const double p : positives)
  {
    for (const double n : negatives)
    {
      wins += p > n ? 1.0 : p == n ? 0.5 : 0.0;
    }
  }
  return wins / (double(positives.size()) * negatives.size());
}

/** Column means and standard deviations of `rows` (a column with no spread gets 1). */
std::pair<Vector, Vector>
Standardisation(const Matrix & rows)
{
  const Vector mean = rows.colwise().mean();
  Vector std(rows.cols());
  for (Eigen::Index j = 0; j < rows.cols(); ++j)
  {
    const double variance =
      rows.rows() > 1 ? (rows.col(j).array() - mean[j]).square().sum() / double(rows.rows() - 1) : 0.0;
    std[j] = variance > 0 ? std::sqrt(variance) : 1.0;
  }
  return { mean, std };
}

Matrix
Standardised(const Matrix & rows, const Vector & mean, const Vector & std)
{
  return (rows.rowwise() - mean.transpose()).array().rowwise() / std.transpose().array();
}

/** Class-balanced, L2-penalised logistic regression by Newton's method; returns (intercept, β). */
Vector
FitLogistic(const Matrix & x, const Vector & y, double ridge)
{
  const Eigen::Index n = x.rows();
  const Eigen::Index p = x.cols();
  Matrix design(n, p + 1);
  design.col(0).setOnes();
  design.rightCols(p) = x;
  const double positives = y.sum();
  const double negatives = double(n) - positives;
  Vector weight(n);
  for (Eigen::Index i = 0; i < n; ++i)
  {
    weight[i] = y[i] > 0.5 ? n / (2 * positives) : n / (2 * negatives);
  }
  Matrix penalty = ridge * Matrix::Identity(p + 1, p + 1);
  penalty(0, 0) = 0;
  Vector beta = Vector::Zero(p + 1);
  for (int iteration = 0; iteration < 50; ++iteration)
  {
    const Vector eta = design * beta;
    Vector probability(n);
    for (Eigen::Index i = 0; i < n; ++i)
    {
      probability[i] = 1 / (1 + std::exp(-eta[i]));
    }
    const Vector gradient = design.transpose() * (weight.cwiseProduct(probability - y)) + penalty * beta;
    const Vector curvature = weight.cwiseProduct(probability.cwiseProduct(Vector::Ones(n) - probability));
    const Matrix hessian =
      design.transpose() * curvature.asDiagonal() * design + penalty + 1e-9 * Matrix::Identity(p + 1, p + 1);
    const Vector step = hessian.ldlt().solve(gradient);
    beta -= step;
    if (step.norm() < 1e-10 * (1 + beta.norm()))
    {
      break;
    }
  }
  return beta;
}

double
Probability(const Vector & beta, const Vector & x)
{
  return 1 / (1 + std::exp(-(beta[0] + beta.tail(beta.size() - 1).dot(x))));
}

/** Distance from each row of `a` to its k-th nearest other row of `a`. */
std::vector<double>
KthNeighbourRadii(const Matrix & a, int k)
{
  std::vector<double> radii(a.rows());
  for (Eigen::Index i = 0; i < a.rows(); ++i)
  {
    std::vector<double> d;
    for (Eigen::Index j = 0; j < a.rows(); ++j)
    {
      if (j != i)
      {
        d.push_back((a.row(i) - a.row(j)).norm());
      }
    }
    std::nth_element(d.begin(), d.begin() + (k - 1), d.end());
    radii[i] = d[k - 1];
  }
  return radii;
}

/** Fraction of the rows of `queries` inside some ball (centre a row of `manifold`, its radius). */
double
CoveredFraction(const Matrix & manifold, const std::vector<double> & radii, const Matrix & queries)
{
  int covered = 0;
  for (Eigen::Index q = 0; q < queries.rows(); ++q)
  {
    for (Eigen::Index m = 0; m < manifold.rows(); ++m)
    {
      if ((queries.row(q) - manifold.row(m)).norm() <= radii[m])
      {
        ++covered;
        break;
      }
    }
  }
  return double(covered) / queries.rows();
}

std::string
Fixed(double value, int digits = 2)
{
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << value;
  return s.str();
}

} // namespace

RealismScore
ScoreRealism(const std::vector<std::vector<double>> & real,
             const std::vector<std::vector<double>> & synthetic,
             const std::vector<std::string> & names,
             const RealismScoreOptions & options)
{
  if (options.k < 1 || !(options.ridge >= 0) || !std::isfinite(options.ridge))
  {
    throw std::invalid_argument("realism score: expected k >= 1 and a finite ridge >= 0");
  }
  const std::size_t needed = static_cast<std::size_t>(options.k) + 1;
  if (real.size() < needed || synthetic.size() < needed)
  {
    throw std::invalid_argument("realism score: expected at least " + std::to_string(needed) +
                                " real and synthetic images each (k = " + std::to_string(options.k) + "), got " +
                                std::to_string(real.size()) + " real and " + std::to_string(synthetic.size()) +
                                " synthetic");
  }
  for (const auto * set : { &real, &synthetic })
  {
    for (const auto & row : *set)
    {
      if (row.size() != names.size())
      {
        throw std::invalid_argument("realism score: every image needs " + std::to_string(names.size()) +
                                    " statistics, got " + std::to_string(row.size()));
      }
    }
  }
  RealismScore score;
  score.real = real.size();
  score.synthetic = synthetic.size();
  score.k = options.k;
  std::vector<std::size_t> used;
  for (std::size_t j = 0; j < names.size(); ++j)
  {
    bool finite = true;
    double low = INFINITY;
    double high = -INFINITY;
    for (const auto * set : { &real, &synthetic })
    {
      for (const auto & row : *set)
      {
        finite = finite && std::isfinite(row[j]);
        low = std::min(low, row[j]);
        high = std::max(high, row[j]);
      }
    }
    if (finite && high > low)
    {
      used.push_back(j);
      score.statistics.push_back(names[j]);
    }
    else
    {
      score.dropped.push_back(names[j]);
    }
  }
  if (used.empty())
  {
    throw std::invalid_argument("realism score: no statistic is finite and varying over the images");
  }
  const auto matrix = [&](const std::vector<std::vector<double>> & rows)
  {
    Matrix m(rows.size(), used.size());
    for (std::size_t i = 0; i < rows.size(); ++i)
    {
      for (std::size_t j = 0; j < used.size(); ++j)
      {
        m(i, j) = rows[i][used[j]];
      }
    }
    return m;
  };
  const Matrix r = matrix(real);
  const Matrix s = matrix(synthetic);

  // Each statistic on its own.
  for (std::size_t j = 0; j < used.size(); ++j)
  {
    std::vector<double> a(r.col(j).data(), r.col(j).data() + r.rows());
    std::vector<double> b(s.col(j).data(), s.col(j).data() + s.rows());
    score.statisticAuc.emplace_back(score.statistics[j], Auc(a, b));
  }
  std::stable_sort(score.statisticAuc.begin(),
                   score.statisticAuc.end(),
                   [](const auto & x, const auto & y) { return std::abs(x.second - 0.5) > std::abs(y.second - 0.5); });

  // Leave one out: all images in one design, synthetic = 1.
  const Eigen::Index n = r.rows() + s.rows();
  Matrix all(n, r.cols());
  all << r, s;
  Vector label(n);
  label << Vector::Zero(r.rows()), Vector::Ones(s.rows());
  std::vector<double> probability(n);
  for (Eigen::Index out = 0; out < n; ++out)
  {
    std::vector<Eigen::Index> keep;
    for (Eigen::Index i = 0; i < n; ++i)
    {
      if (i != out)
      {
        keep.push_back(i);
      }
    }
    Matrix train(keep.size(), all.cols());
    Vector y(keep.size());
    std::vector<Eigen::Index> trainReal;
    for (std::size_t i = 0; i < keep.size(); ++i)
    {
      train.row(i) = all.row(keep[i]);
      y[i] = label[keep[i]];
      if (label[keep[i]] < 0.5)
      {
        trainReal.push_back(static_cast<Eigen::Index>(i));
      }
    }
    Matrix realRows(trainReal.size(), all.cols());
    for (std::size_t i = 0; i < trainReal.size(); ++i)
    {
      realRows.row(i) = train.row(trainReal[i]);
    }
    const auto [mean, std] = Standardisation(realRows);
    const Vector beta = FitLogistic(Standardised(train, mean, std), y, options.ridge);
    const Vector x = ((all.row(out).transpose() - mean).array() / std.array()).matrix();
    probability[out] = Probability(beta, x);
  }
  score.realProbability.assign(probability.begin(), probability.begin() + r.rows());
  score.syntheticProbability.assign(probability.begin() + r.rows(), probability.end());
  score.auc = Auc(score.realProbability, score.syntheticProbability);
  const auto fraction = [](const std::vector<double> & p, bool above) {
    return double(std::count_if(p.begin(), p.end(), [&](double v) { return above ? v >= 0.5 : v < 0.5; })) / p.size();
  };
  score.balancedAccuracy = 0.5 * (fraction(score.syntheticProbability, true) + fraction(score.realProbability, false));

  // Improved precision and recall, standardised by the whole real set.
  const auto [mean, std] = Standardisation(r);
  const Matrix rz = Standardised(r, mean, std);
  const Matrix sz = Standardised(s, mean, std);
  score.precision = CoveredFraction(rz, KthNeighbourRadii(rz, options.k), sz);
  score.recall = CoveredFraction(sz, KthNeighbourRadii(sz, options.k), rz);
  return score;
}

RealismScore
ScoreRealism(const RealismReport & report, const RealismScoreOptions & options)
{
  std::vector<std::string> names;
  for (const auto & c : report.statistics)
  {
    names.push_back(c.statistic);
  }
  const auto rows = [](const std::vector<ImageStatistics> & images)
  {
    std::vector<std::vector<double>> out;
    for (const auto & image : images)
    {
      std::vector<double> row;
      for (const auto & [name, value] : ScalarStatistics(image))
      {
        row.push_back(value);
      }
      out.push_back(row);
    }
    return out;
  };
  return ScoreRealism(rows(report.references), rows(report.synthetics), names, options);
}

nlohmann::json
ToJson(const RealismScore & score)
{
  nlohmann::json j;
  j["real"] = score.real;
  j["synthetic"] = score.synthetic;
  j["auc"] = score.auc;
  j["balancedAccuracy"] = score.balancedAccuracy;
  j["k"] = score.k;
  j["precision"] = score.precision;
  j["recall"] = score.recall;
  j["statistics"] = score.statistics;
  j["dropped"] = score.dropped;
  nlohmann::json separation = nlohmann::json::array();
  for (const auto & [name, auc] : score.statisticAuc)
  {
    separation.push_back({ { "statistic", name }, { "auc", auc } });
  }
  j["statisticAuc"] = separation;
  j["realProbability"] = score.realProbability;
  j["syntheticProbability"] = score.syntheticProbability;
  return j;
}

std::string
MarkdownTable(const RealismScore & score)
{
  std::ostringstream s;
  s << "| measure | value |\n|---|---|\n";
  s << "| images | " << score.synthetic << " synthetic, " << score.real << " real |\n";
  s << "| classifier AUC (leave-one-out; 0.5 = cannot tell) | " << Fixed(score.auc) << " |\n";
  s << "| classifier balanced accuracy | " << Fixed(score.balancedAccuracy) << " |\n";
  s << "| improved precision (k = " << score.k << ") | " << Fixed(score.precision) << " |\n";
  s << "| improved recall (k = " << score.k << ") | " << Fixed(score.recall) << " |\n";
  s << "\n| statistic | AUC alone (synthetic above real) |\n|---|---|\n";
  for (std::size_t i = 0; i < score.statisticAuc.size() && i < 8; ++i)
  {
    s << "| " << score.statisticAuc[i].first << " | " << Fixed(score.statisticAuc[i].second) << " |\n";
  }
  return s.str();
}

} // namespace vdrr
