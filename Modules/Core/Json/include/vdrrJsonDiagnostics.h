#ifndef vdrrJsonDiagnostics_h
#define vdrrJsonDiagnostics_h

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

namespace vdrr
{

/** The pieces of every reader's one-line error messages (JSON paths, quoted values, "did you
 * mean"), so that every format, and a views block inside a scene file, is reported in the same
 * words. JsonValueReader composes its messages from them; the tree readers of IO/VesselFormats use
 * them for their own fields. */

/** `path.key`, or `key` at the document's top level (empty path). */
inline std::string
JsonMember(const std::string & path, const std::string & key)
{
  return path.empty() ? key : path + "." + key;
}

/** `path[index]`. */
inline std::string
JsonElement(const std::string & path, std::size_t index)
{
  return path + "[" + std::to_string(index) + "]";
}

/** `text` as a JSON string literal, quotes and escapes included. */
inline std::string
JsonQuoted(const std::string & text)
{
  // replace: a message about a bad string must not itself throw on invalid UTF-8.
  return nlohmann::json(text).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

/** The offending value as JSON, short enough for a one-line message; nullptr stands for a key that
 * is not there. */
inline std::string
ShownJsonValue(const nlohmann::json * value)
{
  if (value == nullptr)
  {
    return "nothing (the key is missing)";
  }
  std::string text = value->dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  constexpr std::size_t longest = 60;
  if (text.size() > longest)
  {
    text = text.substr(0, longest - 3) + "...";
  }
  return text;
}

/** Edit distance with adjacent transpositions (optimal string alignment), so that "LDA" is one
 * edit from "LAD" as a reader would count it. */
inline std::size_t
EditDistance(const std::string & a, const std::string & b)
{
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i)
  {
    d[i][0] = i;
  }
  for (std::size_t j = 0; j <= b.size(); ++j)
  {
    d[0][j] = j;
  }
  for (std::size_t i = 1; i <= a.size(); ++i)
  {
    for (std::size_t j = 1; j <= b.size(); ++j)
    {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({ d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost });
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
      {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[a.size()][b.size()];
}

/** ` (did you mean "x"?)` for the nearest candidate when it is plausibly a typo of `word`,
 * otherwise ` (listName: "a", "b", ...)`, so that the message always says what would be accepted.
 * The first of equally near candidates wins; at most 12 are listed. */
inline std::string
NearestSuggestion(const std::string & word, const std::vector<std::string> & candidates, const std::string & listName)
{
  const std::string * nearest = nullptr;
  std::size_t best = 0;
  for (const auto & candidate : candidates)
  {
    // A word cut short or with a unit left off ("angle" for "angle_deg") counts as one edit.
    const bool prefix = !word.empty() && (candidate.rfind(word, 0) == 0 || word.rfind(candidate, 0) == 0);
    const std::size_t distance = prefix ? 1 : EditDistance(word, candidate);
    if (nearest == nullptr || distance < best)
    {
      nearest = &candidate;
      best = distance;
    }
  }
  // Plausible: at most half of the longer name changed.
  if (nearest != nullptr && 2 * best <= std::max(word.size(), nearest->size()))
  {
    return " (did you mean " + JsonQuoted(*nearest) + "?)";
  }
  std::string list;
  constexpr std::size_t shown = 12;
  for (std::size_t i = 0; i < candidates.size() && i < shown; ++i)
  {
    list += (i == 0 ? "" : ", ") + JsonQuoted(candidates[i]);
  }
  if (candidates.size() > shown)
  {
    list += ", ...";
  }
  return " (" + listName + ": " + list + ")";
}

} // namespace vdrr

#endif // vdrrJsonDiagnostics_h
