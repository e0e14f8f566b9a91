#include "vdrrJsonParser.h"

#include "vdrrFileText.h"
#include "vdrrInputError.h"
#include "vdrrJsonDiagnostics.h"

#include <filesystem>
#include <memory>
#include <set>
#include <vector>

namespace vdrr
{

namespace
{

using nlohmann::json;

/** The parser's callback for ParseJsonText: follows the JSON path through the parser's events,
 * refusing a key given twice. Copies share one state (nlohmann copies the callback), so that the
 * path of the value being read is still known when the parser itself throws. */
class StrictJsonCallback
{
public:
  explicit StrictJsonCallback(std::string file)
    : m_File(std::move(file))
    , m_Frames(std::make_shared<std::vector<Frame>>())
  {
  }

  bool operator()(int, json::parse_event_t event, json & parsed)
  {
    std::vector<Frame> & frames = *m_Frames;
    switch (event)
    {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        Enter();
        frames.emplace_back();
        frames.back().isArray = event == json::parse_event_t::array_start;
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        frames.pop_back();
        break;
      case json::parse_event_t::key:
      {
        Frame & frame = frames.back();
        frame.key = parsed.get<std::string>();
        if (!frame.keys.insert(frame.key).second)
        {
          throw InputError(m_File, ContainerPath(), "key " + JsonQuoted(frame.key) + " given twice");
        }
        break;
      }
      case json::parse_event_t::value:
        Enter();
        break;
    }
    return true;
  }

  /** JSON path of the value the parser is reading now: the current key's, or the next element's. */
  std::string PendingPath() const
  {
    if (m_Frames->empty())
    {
      return "";
    }
    const Frame & inner = m_Frames->back();
    return inner.isArray ? JsonElement(ContainerPath(), inner.next) : JsonMember(ContainerPath(), inner.key);
  }

private:
  struct Frame
  {
    bool isArray = false;
    std::size_t next = 0; ///< for arrays: the number of elements begun
    std::string key;      ///< for objects: the current key
    std::set<std::string> keys;
  };

  /** A value starts: in an array it takes the next index. */
  void Enter()
  {
    if (!m_Frames->empty() && m_Frames->back().isArray)
    {
      ++m_Frames->back().next;
    }
  }

  /** JSON path of the innermost open container. */
  std::string ContainerPath() const
  {
    const std::vector<Frame> & frames = *m_Frames;
    std::string path;
    for (std::size_t i = 0; i + 1 < frames.size(); ++i)
    {
      path = frames[i].isArray ? JsonElement(path, frames[i].next - 1) : JsonMember(path, frames[i].key);
    }
    return path;
  }

  std::string m_File;
  std::shared_ptr<std::vector<Frame>> m_Frames;
};

/** nlohmann's message without its "[json.exception.parse_error.101] " prefix. */
std::string
WithoutExceptionId(const std::string & message)
{
  const auto bracket = message.find("] ");
  return message.rfind("[json.exception", 0) == 0 && bracket != std::string::npos ? message.substr(bracket + 2)
                                                                                  : message;
}

} // namespace

nlohmann::json
ParseJsonText(const std::string & text, const std::string & file)
{
  const StrictJsonCallback callback(file);
  try
  {
    return json::parse(text, callback);
  }
  catch (const json::parse_error & e)
  {
    throw InputError(file, "", "invalid JSON: " + WithoutExceptionId(e.what()));
  }
  catch (const json::out_of_range & e)
  {
    // The one out_of_range the parser throws: a number that overflows a double (406).
    const std::string message = WithoutExceptionId(e.what());
    const auto quote = message.find('\'');
    const std::string number =
      quote == std::string::npos ? std::string() : message.substr(quote + 1, message.rfind('\'') - quote - 1);
    throw InputError(
      file, callback.PendingPath(), "expected a finite number, got " + number + " (beyond the range of a double)");
  }
}

nlohmann::json
ReadJsonFile(const std::string & file)
{
  std::error_code ignored;
  if (std::filesystem::is_directory(file, ignored))
  {
    throw InputError(file, "", "is a directory, expected a JSON file");
  }
  return ParseJsonText(ReadFileText(file), file);
}

} // namespace vdrr
