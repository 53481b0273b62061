// A small DOM of an SVG file for tests: libexpat checks that the text is
// well-formed XML (nesting, quoting, entities, one root) and the elements are
// kept as a tree; plus parsers for the bits of SVG that parapath_render
// writes (absolute path data, translate(), numbers).
//
// Plain values; thread-compatible.

#ifndef PARAPATH_TESTS_UNIT_RENDER_SVG_DOM_H_
#define PARAPATH_TESTS_UNIT_RENDER_SVG_DOM_H_

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace parapath::testing_svg {

struct Element {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::vector<std::unique_ptr<Element>> children;
  std::string text;  // Character data directly inside this element.

  // The attribute's value, or nullopt.
  [[nodiscard]] std::optional<std::string> Attr(const std::string& attr) const;
  // The attribute as a number; NaN when absent or not a number.
  [[nodiscard]] double Number(const std::string& attr) const;
  // This element and all below it, in document order.
  [[nodiscard]] std::vector<const Element*> Descendants() const;
  // The first element (this one included) with id == `id`, or nullptr.
  [[nodiscard]] const Element* FindById(const std::string& id) const;
  // Every element named `tag`, this one included.
  [[nodiscard]] std::vector<const Element*> FindAll(const std::string& tag) const;
  // All text below this element, concatenated.
  [[nodiscard]] std::string AllText() const;
};

struct Document {
  std::unique_ptr<Element> root;  // Null when the text is not well-formed.
  std::string error;              // Expat's message and line, when root is null.
};

// Parses `xml` with expat (no external entities are read).
[[nodiscard]] Document ParseXml(const std::string& xml);

struct Point {
  double x = 0.0;
  double y = 0.0;
};

// One command of SVG path data with its numbers, e.g. {'A', {r, r, 0, 0, 0, x, y}}.
struct PathCommand {
  char command = 0;
  std::vector<double> args;
};

// Path data of absolute commands (M L H V A Q Z) as parapath_render writes
// it; nullopt when it has anything else or a command has the wrong count of
// numbers.
[[nodiscard]] std::optional<std::vector<PathCommand>> ParsePathData(const std::string& d);

// The subpaths of path data: for each M ... Z, its vertices (the end points of
// its commands, with H and V resolved).
[[nodiscard]] std::vector<std::vector<Point>> Subpaths(const std::vector<PathCommand>& d);

// "translate(X,Y)" -> (X, Y).
[[nodiscard]] std::optional<Point> ParseTranslate(const std::string& transform);

}  // namespace parapath::testing_svg

#endif  // PARAPATH_TESTS_UNIT_RENDER_SVG_DOM_H_
