#pragma once
// Errors in a scene file, each naming the file, line, column and key, with a hint.

#include <stdexcept>
#include <string>
#include <vector>

namespace molten::scene {

struct Diagnostic {
  std::string file;
  long line = 0;    // 1-based; 0 when the position is unknown
  long column = 0;
  std::string key;  // dotted path, e.g. "object[2].heat.conductance"
  std::string message;
  std::string hint;  // how to fix it; may be empty

  // "file:line:column: key: message (hint)", the form compilers and editors understand.
  [[nodiscard]] std::string format() const;
};

// Thrown when a scene is invalid; what() lists every diagnostic, one per line.
class SceneError : public std::runtime_error {
 public:
  explicit SceneError(std::vector<Diagnostic> diagnostics);
  [[nodiscard]] const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

// The closest of `candidates` to `word` by edit distance, or "" if none is close.
std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace molten::scene
