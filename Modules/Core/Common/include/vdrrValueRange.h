#ifndef vdrrValueRange_h
#define vdrrValueRange_h

#include "vdrrInputError.h"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>

namespace vdrr
{

/** \class ValueRange
 * \brief The values a parameter may take: an interval of finite numbers, open or closed at each
 * end, whole numbers only if asked. The one range check of the project: the settings table, the
 * JSON readers, the command lines and the parameter structs' Validate() all describe their limits
 * with it, so that a limit and the words of its message are written once.
 */
class ValueRange
{
public:
  static constexpr double Infinity = std::numeric_limits<double>::infinity();

  /** [minimum, maximum] */
  static ValueRange Closed(double minimum, double maximum) { return { minimum, true, maximum, true }; }
  /** (minimum, maximum] */
  static ValueRange LeftOpen(double minimum, double maximum) { return { minimum, false, maximum, true }; }
  /** [minimum, maximum) */
  static ValueRange RightOpen(double minimum, double maximum) { return { minimum, true, maximum, false }; }
  /** [minimum, ∞) */
  static ValueRange AtLeast(double minimum) { return { minimum, true, Infinity, false }; }
  /** (minimum, ∞) */
  static ValueRange Above(double minimum) { return { minimum, false, Infinity, false }; }
  /** Any finite number. */
  static ValueRange Finite() { return { -Infinity, false, Infinity, false }; }

  /** The same range, with 0 allowed besides as a sentinel that means `meaning`: a single energy of
   * 0 means the whole spectrum. */
  ValueRange OrZero(const char * meaning) const
  {
    ValueRange copy = *this;
    copy.m_ZeroMeans = meaning;
    return copy;
  }

  /** The same range, whole numbers only. */
  ValueRange Integers() const
  {
    ValueRange copy = *this;
    copy.m_Integer = true;
    return copy;
  }

  bool Contains(double value) const
  {
    if (m_ZeroMeans != nullptr && value == 0)
    {
      return true;
    }
    return std::isfinite(value) && (m_MinimumIncluded ? value >= m_Minimum : value > m_Minimum) &&
           (m_MaximumIncluded ? value <= m_Maximum : value < m_Maximum) && (!m_Integer || value == std::floor(value));
  }

  double Minimum() const { return m_Minimum; }
  double Maximum() const { return m_Maximum; }
  bool MinimumIncluded() const { return m_MinimumIncluded; }
  bool MaximumIncluded() const { return m_MaximumIncluded; }
  bool IsInteger() const { return m_Integer; }
  /** What 0 means when OrZero() allows it besides the interval, or nullptr. */
  const char * ZeroMeans() const { return m_ZeroMeans; }

  /** What a message expects, from the quantity's noun ("a fraction", "a number of frames") and unit:
   * `a fraction in [0, 0.95]`, `a tube voltage in (20, 150] kV`; a range open above reads
   * `a positive speed in mm/s`, `a non-negative number`, `a duration >= 1 s`; any finite number
   * reads `a finite number`; OrZero() puts `0 (meaning) or ` in front. */
  std::string Describe(const std::string & noun, const std::string & unit = "") const
  {
    if (m_ZeroMeans != nullptr)
    {
      ValueRange interval = *this;
      interval.m_ZeroMeans = nullptr;
      return std::string("0 (") + m_ZeroMeans + ") or " + interval.Describe(noun, unit);
    }
    const std::string inUnit = unit.empty() ? "" : " " + unit;
    if (std::isfinite(m_Maximum))
    {
      return noun + " in " + (m_MinimumIncluded ? "[" : "(") + Number(m_Minimum) + ", " + Number(m_Maximum) +
             (m_MaximumIncluded ? "]" : ")") + inUnit;
    }
    if (!std::isfinite(m_Minimum))
    {
      return WithAdjective("finite", noun) + (unit.empty() ? "" : " in " + unit);
    }
    if (m_Minimum == 0)
    {
      return WithAdjective(m_MinimumIncluded ? "non-negative" : "positive", noun) + (unit.empty() ? "" : " in " + unit);
    }
    return noun + (m_MinimumIncluded ? " >= " : " > ") + Number(m_Minimum) + inUnit;
  }

  /** A limit as people write it: 1e+09 reads 1e9, 4294967295 in full. */
  static std::string Number(double value)
  {
    std::ostringstream s;
    const double exponent = value > 0 ? std::round(std::log10(value)) : 0;
    if (exponent >= 5 && value == std::pow(10.0, exponent))
    {
      s << "1e" << exponent; // 1e9, not 1000000000
      return s.str();
    }
    s << std::setprecision(15) << value; // 4294967295 in full, 0.95 without noise
    std::string text = s.str();
    const auto e = text.find("e+");
    if (e != std::string::npos)
    {
      std::size_t digits = e + 2;
      while (digits + 1 < text.size() && text[digits] == '0')
      {
        ++digits;
      }
      text = text.substr(0, e + 1) + text.substr(digits);
    }
    return text;
  }

private:
  ValueRange(double minimum, bool minimumIncluded, double maximum, bool maximumIncluded)
    : m_Minimum(minimum)
    , m_Maximum(maximum)
    , m_MinimumIncluded(minimumIncluded)
    , m_MaximumIncluded(maximumIncluded)
  {
  }

  /** "a number" with "positive" reads "a positive number"; a noun without an article is kept. */
  static std::string WithAdjective(const std::string & adjective, const std::string & noun)
  {
    if (noun.rfind("a ", 0) == 0 || noun.rfind("an ", 0) == 0)
    {
      return "a " + adjective + noun.substr(noun.find(' '));
    }
    return adjective + " " + noun;
  }

  double m_Minimum;
  double m_Maximum;
  bool m_MinimumIncluded;
  bool m_MaximumIncluded;
  bool m_Integer = false;
  const char * m_ZeroMeans = nullptr;
};

/** Check a parameter that no file has named yet (a struct's Validate(), an option): unless `range`
 * contains `value`, throws InputError("", field, "expected <range.Describe(noun, unit)>, got
 * <value>"); readers re-home it with InputError::In(). */
inline void
RequireInRange(const std::string & field,
               double value,
               const ValueRange & range,
               const std::string & noun,
               const std::string & unit = "")
{
  if (!range.Contains(value))
  {
    std::ostringstream problem;
    problem << "expected " << range.Describe(noun, unit) << ", got " << value;
    throw InputError("", field, problem.str());
  }
}

/** RequireInRange for each component of a vector (an Eigen vector, a std::array): a point's
 * coordinates finite, each semi-axis positive. The field of component i is `field[i]`. */
template<typename TVector>
void
RequireEachInRange(const std::string & field,
                   const TVector & value,
                   const ValueRange & range,
                   const std::string & noun,
                   const std::string & unit = "")
{
  for (int i = 0; i < static_cast<int>(value.size()); ++i)
  {
    RequireInRange(field + "[" + std::to_string(i) + "]", value[i], range, noun, unit);
  }
}

} // namespace vdrr

#endif
