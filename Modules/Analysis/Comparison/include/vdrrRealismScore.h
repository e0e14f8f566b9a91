#ifndef vdrrRealismScore_h
#define vdrrRealismScore_h

#include "vdrrRealismReport.h"

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

namespace vdrr
{

/** How ScoreRealism judges a set of synthetic images against a set of real ones. */
struct RealismScoreOptions
{
  /** Neighbours of the improved precision and recall (Kynkäänniemi et al., NeurIPS 2019, use 3). */
  int k = 3;
  /** L2 penalty λ of the logistic regression on standardised statistics (intercept not penalised):
   * a few dozen real frames and two dozen statistics need some. */
  double ridge = 1.0;
};

/** Whether a simple classifier can tell synthetic frames from real ones, and how much of the real
 * frames' variety the synthetic ones cover: a realism score a user can rerun on any two sets.
 *
 * - Classifier: class-balanced, L2-penalised logistic regression on the scalar statistics
 *   (ScalarStatistics), standardised by the real frames of each training fold, trained leave one
 *   out: every image is scored by a model that never saw it. AUC 0.5 is chance (cannot tell them
 *   apart), 1.0 is perfect separation.
 * - Improved precision and recall in the same statistics standardised by the whole real set: each
 *   real image is a ball reaching its k-th nearest real neighbour, each synthetic image one reaching
 *   its k-th nearest synthetic neighbour; precision is the fraction of synthetic images inside some
 *   real ball (they look like some real frame), recall the fraction of real images inside some
 *   synthetic ball (their kind is produced).
 *
 * Statistics that are not finite on every image, or constant over both sets, are left out and
 * listed. */
struct RealismScore
{
  std::vector<std::string> statistics; ///< the statistics used, in ScalarStatistics() order
  std::vector<std::string> dropped;    ///< left out: not finite everywhere, or constant
  std::size_t real = 0;
  std::size_t synthetic = 0;
  int k = 3;
  double auc = 0;              ///< leave-one-out ROC AUC of P(synthetic)
  double balancedAccuracy = 0; ///< (sensitivity + specificity) / 2 at P(synthetic) = 0.5
  double precision = 0;
  double recall = 0;
  std::vector<double> realProbability;      ///< leave-one-out P(synthetic) of each real image
  std::vector<double> syntheticProbability; ///< and of each synthetic image
  /** Each statistic's own AUC (synthetic above real), most separating first (|AUC − 0.5| largest). */
  std::vector<std::pair<std::string, double>> statisticAuc;
};

/** Score feature rows (one row per image, one column per name). Throws std::invalid_argument when
 * either set has fewer than k + 1 images, rows differ in length from the names, or no statistic is
 * usable. */
RealismScore ScoreRealism(const std::vector<std::vector<double>> & real,
                          const std::vector<std::vector<double>> & synthetic,
                          const std::vector<std::string> & names,
                          const RealismScoreOptions & options = {});

/** The same on a realism report's statistics (references are the real set). */
RealismScore ScoreRealism(const RealismReport & report, const RealismScoreOptions & options = {});

nlohmann::json ToJson(const RealismScore & score);

/** Markdown: the four figures, then the statistics that separate most. */
std::string MarkdownTable(const RealismScore & score);

} // namespace vdrr

#endif
