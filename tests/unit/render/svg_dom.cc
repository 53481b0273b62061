#include "tests/unit/render/svg_dom.h"

#include <expat.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <utility>

namespace parapath::testing_svg {
namespace {

struct Builder {
  std::unique_ptr<Element> root;
  std::vector<Element*> open;
};

void OnStart(void* data, const XML_Char* name, const XML_Char** attrs) {
  auto* b = static_cast<Builder*>(data);
  auto element = std::make_unique<Element>();
  element->name = name;
  for (int i = 0; attrs[i] != nullptr; i += 2) {
    element->attributes[attrs[i]] = attrs[i + 1];
  }
  Element* raw = element.get();
  if (b->open.empty()) {
    b->root = std::move(element);
  } else {
    b->open.back()->children.push_back(std::move(element));
  }
  b->open.push_back(raw);
}

void OnEnd(void* data, const XML_Char* /*name*/) {
  static_cast<Builder*>(data)->open.pop_back();
}

void OnText(void* data, const XML_Char* s, int len) {
  auto* b = static_cast<Builder*>(data);
  if (!b->open.empty()) b->open.back()->text.append(s, static_cast<size_t>(len));
}

}  // namespace

std::optional<std::string> Element::Attr(const std::string& attr) const {
  auto it = attributes.find(attr);
  if (it == attributes.end()) return std::nullopt;
  return it->second;
}

double Element::Number(const std::string& attr) const {
  const std::optional<std::string> v = Attr(attr);
  if (!v.has_value() || v->empty()) return std::numeric_limits<double>::quiet_NaN();
  char* end = nullptr;
  const double x = std::strtod(v->c_str(), &end);
  if (*end != '\0') return std::numeric_limits<double>::quiet_NaN();
  return x;
}

std::vector<const Element*> Element::Descendants() const {
  std::vector<const Element*> out = {this};
  for (const auto& c : children) {
    std::vector<const Element*> below = c->Descendants();
    out.insert(out.end(), below.begin(), below.end());
  }
  return out;
}

const Element* Element::FindById(const std::string& id) const {
  for (const Element* e : Descendants()) {
    if (e->Attr("id") == id) return e;
  }
  return nullptr;
}

std::vector<const Element*> Element::FindAll(const std::string& tag) const {
  std::vector<const Element*> out;
  for (const Element* e : Descendants()) {
    if (e->name == tag) out.push_back(e);
  }
  return out;
}

std::string Element::AllText() const {
  std::string out;
  for (const Element* e : Descendants()) out += e->text;
  return out;
}

Document ParseXml(const std::string& xml) {
  Document doc;
  Builder builder;
  XML_Parser parser = XML_ParserCreate("UTF-8");
  XML_SetUserData(parser, &builder);
  XML_SetElementHandler(parser, OnStart, OnEnd);
  XML_SetCharacterDataHandler(parser, OnText);
  const XML_Status status =
      XML_Parse(parser, xml.data(), static_cast<int>(xml.size()), /*isFinal=*/1);
  if (status != XML_STATUS_OK) {
    std::ostringstream msg;
    msg << XML_ErrorString(XML_GetErrorCode(parser)) << " at line "
        << XML_GetCurrentLineNumber(parser) << " column "
        << XML_GetCurrentColumnNumber(parser);
    doc.error = msg.str();
  } else {
    doc.root = std::move(builder.root);
  }
  XML_ParserFree(parser);
  return doc;
}

std::optional<std::vector<PathCommand>> ParsePathData(const std::string& d) {
  std::vector<PathCommand> out;
  size_t i = 0;
  const auto skip = [&] {
    while (i < d.size() && (d[i] == ' ' || d[i] == ',')) ++i;
  };
  while (true) {
    skip();
    if (i >= d.size()) break;
    const char c = d[i++];
    size_t count = 0;
    switch (c) {
      case 'M':
      case 'L':
        count = 2;
        break;
      case 'H':
      case 'V':
        count = 1;
        break;
      case 'Q':
        count = 4;
        break;
      case 'A':
        count = 7;
        break;
      case 'Z':
        count = 0;
        break;
      default:
        return std::nullopt;
    }
    PathCommand cmd;
    cmd.command = c;
    for (size_t k = 0; k < count; ++k) {
      skip();
      const char* start = d.c_str() + i;
      char* end = nullptr;
      const double x = std::strtod(start, &end);
      if (end == start) return std::nullopt;
      i += static_cast<size_t>(end - start);
      cmd.args.push_back(x);
    }
    out.push_back(std::move(cmd));
  }
  return out;
}

std::vector<std::vector<Point>> Subpaths(const std::vector<PathCommand>& d) {
  std::vector<std::vector<Point>> out;
  Point current;
  for (const PathCommand& c : d) {
    switch (c.command) {
      case 'M':
        current = {c.args[0], c.args[1]};
        out.push_back({current});
        break;
      case 'L':
        current = {c.args[0], c.args[1]};
        break;
      case 'H':
        current.x = c.args[0];
        break;
      case 'V':
        current.y = c.args[0];
        break;
      case 'Q':
        current = {c.args[2], c.args[3]};
        break;
      case 'A':
        current = {c.args[5], c.args[6]};
        break;
      default:  // 'Z'
        continue;
    }
    if (c.command != 'M' && !out.empty()) out.back().push_back(current);
  }
  return out;
}

std::optional<Point> ParseTranslate(const std::string& transform) {
  Point p;
  char tail = 0;
  if (std::sscanf(transform.c_str(), "translate(%lf,%lf%c", &p.x, &p.y, &tail) != 3 ||
      tail != ')') {
    return std::nullopt;
  }
  return p;
}

}  // namespace parapath::testing_svg
