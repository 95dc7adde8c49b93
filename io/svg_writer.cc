#include "io/svg_writer.h"

#include <charconv>
#include <cmath>
#include <initializer_list>
#include <system_error>

#include "geometry/demand.h"

namespace finemotion::io {
namespace {

// A thousandth of a pixel is far below what any renderer shows, and three decimals keep
// figures with thousands of map cells small.
constexpr int kPixelDecimals = 3;

// Fixed notation of the largest finite double needs 309 integer digits.
constexpr int kNumberBufferSize = 330;

// Elements are built by appending views rather than with "literal" + std::string: that is
// shorter here, and g++ 12 reports a false -Wrestrict for the latter at -O2.
std::string Cat(std::initializer_list<std::string_view> parts) {
  std::size_t size = 0;
  for (const std::string_view part : parts) size += part.size();
  std::string text;
  text.reserve(size);
  for (const std::string_view part : parts) text += part;
  return text;
}

// A pixel quantity (coordinate, length, font size, angle) as compact text: at most three
// decimals, trailing zeros dropped, never "-0", never NaN.
std::string Px(double value) {
  FM_DEMAND(std::isfinite(value), "non-finite number in an SVG document");
  char buffer[kNumberBufferSize];
  const auto result = std::to_chars(buffer, buffer + kNumberBufferSize, value,
                                    std::chars_format::fixed, kPixelDecimals);
  FM_DEMAND(result.ec == std::errc(), "to_chars buffer too small");
  std::string text(buffer, result.ptr);
  text.erase(text.find_last_not_of('0') + 1);  // there is always a '.', so digits stay
  if (text.back() == '.') text.pop_back();
  // -0.0001 rounds to "-0"; a sign on zero is noise.
  if (text == "-0") text = "0";
  return text;
}

std::string Attribute(std::string_view name, std::string_view value) {
  return Cat({" ", name, "=\"", XmlEscape(value), "\""});
}

std::string PxAttribute(std::string_view name, double value) {
  return Cat({" ", name, "=\"", Px(value), "\""});
}

std::string StyleAttributes(const SvgStyle& style) {
  FM_DEMAND(std::isfinite(style.stroke_width) && style.stroke_width >= 0,
            "SVG stroke width must be finite and non-negative");
  FM_DEMAND(style.fill_opacity >= 0 && style.fill_opacity <= 1,
            "SVG fill opacity must be in [0, 1]");
  std::string text = Attribute("fill", style.fill);
  if (style.fill_opacity != 1.0) text += PxAttribute("fill-opacity", style.fill_opacity);
  text += Attribute("stroke", style.stroke);
  if (style.stroke != "none") {
    text += PxAttribute("stroke-width", style.stroke_width);
    if (!style.dash.empty()) text += Attribute("stroke-dasharray", style.dash);
  }
  return text;
}

std::string Points(const std::vector<Eigen::Vector2d>& points) {
  std::string text;
  for (const Eigen::Vector2d& p : points) {
    if (!text.empty()) text += ' ';
    text += Px(p.x());
    text += ',';
    text += Px(p.y());
  }
  return text;
}

// One element per line, indented by nesting depth, so the file diffs and reads well.
void AppendElement(std::string& body, int depth, std::string_view element) {
  body.append(2 * static_cast<std::size_t>(depth + 1), ' ');
  body += element;
  body += '\n';
}

}  // namespace

SvgWriter::SvgWriter(double width_px, double height_px) : width_(width_px), height_(height_px) {
  FM_DEMAND(std::isfinite(width_) && width_ > 0, "SVG width must be positive");
  FM_DEMAND(std::isfinite(height_) && height_ > 0, "SVG height must be positive");
}

void SvgWriter::Title(std::string_view text) {
  const std::string element = Cat({"<title>", XmlEscape(text), "</title>"});
  // A viewer takes the document's name from a <title> that is the first child of <svg>;
  // inside a group the title names that group and stays where it is.
  if (open_groups_ == 0) {
    std::string first;
    AppendElement(first, 0, element);
    body_.insert(0, first);
  } else {
    AppendElement(body_, open_groups_, element);
  }
}

void SvgWriter::Line(double x1, double y1, double x2, double y2, const SvgStyle& style) {
  AppendElement(body_, open_groups_,
                Cat({"<line", PxAttribute("x1", x1), PxAttribute("y1", y1), PxAttribute("x2", x2),
                     PxAttribute("y2", y2), StyleAttributes(style), "/>"}));
}

void SvgWriter::Polyline(const std::vector<Eigen::Vector2d>& points, const SvgStyle& style) {
  AppendElement(body_, open_groups_,
                Cat({"<polyline points=\"", Points(points), "\"", StyleAttributes(style), "/>"}));
}

void SvgWriter::Polygon(const std::vector<Eigen::Vector2d>& points, const SvgStyle& style) {
  AppendElement(body_, open_groups_,
                Cat({"<polygon points=\"", Points(points), "\"", StyleAttributes(style), "/>"}));
}

void SvgWriter::Rect(double x, double y, double width, double height, const SvgStyle& style) {
  // SVG makes a negative size an error that hides the element; here it is a caller bug.
  FM_DEMAND(width >= 0 && height >= 0, "SVG rect size must be non-negative");
  AppendElement(body_, open_groups_,
                Cat({"<rect", PxAttribute("x", x), PxAttribute("y", y), PxAttribute("width", width),
                     PxAttribute("height", height), StyleAttributes(style), "/>"}));
}

void SvgWriter::Circle(double cx, double cy, double radius, const SvgStyle& style) {
  FM_DEMAND(radius >= 0, "SVG circle radius must be non-negative");
  AppendElement(body_, open_groups_,
                Cat({"<circle", PxAttribute("cx", cx), PxAttribute("cy", cy),
                     PxAttribute("r", radius), StyleAttributes(style), "/>"}));
}

void SvgWriter::Text(double x, double y, std::string_view text, const SvgTextStyle& style) {
  FM_DEMAND(style.anchor == "start" || style.anchor == "middle" || style.anchor == "end",
            "SVG text anchor must be start, middle or end");
  FM_DEMAND(std::isfinite(style.size) && style.size > 0, "SVG font size must be positive");
  std::string element =
      Cat({"<text", PxAttribute("x", x), PxAttribute("y", y),
           Attribute("font-family", "sans-serif"), PxAttribute("font-size", style.size),
           Attribute("text-anchor", style.anchor), Attribute("fill", style.fill)});
  if (style.bold) element += Attribute("font-weight", "bold");
  if (style.rotate_deg != 0.0) {
    // SVG's rotate is clockwise on screen because y points down, as SvgTextStyle means it.
    element +=
        Attribute("transform", Cat({"rotate(", Px(style.rotate_deg), " ", Px(x), " ", Px(y), ")"}));
  }
  element += Cat({">", XmlEscape(text), "</text>"});
  AppendElement(body_, open_groups_, element);
}

void SvgWriter::BeginGroup(std::string_view id) {
  AppendElement(body_, open_groups_, id.empty() ? "<g>" : Cat({"<g", Attribute("id", id), ">"}));
  ++open_groups_;
}

std::string SvgWriter::DefineClipRect(double x, double y, double width, double height) {
  FM_DEMAND(width >= 0 && height >= 0, "SVG clip rect size must be non-negative");
  const std::string id = "clip-" + std::to_string(++clip_rects_);
  AppendElement(body_, open_groups_,
                Cat({"<defs><clipPath", Attribute("id", id), "><rect", PxAttribute("x", x),
                     PxAttribute("y", y), PxAttribute("width", width),
                     PxAttribute("height", height), "/></clipPath></defs>"}));
  return id;
}

void SvgWriter::BeginClipGroup(std::string_view clip_id) {
  FM_DEMAND(!clip_id.empty(), "a clip group needs the id of a clip rect");
  AppendElement(body_, open_groups_,
                Cat({"<g", Attribute("clip-path", Cat({"url(#", clip_id, ")"})), ">"}));
  ++open_groups_;
}

void SvgWriter::EndGroup() {
  FM_DEMAND(open_groups_ > 0, "EndGroup without an open group");
  --open_groups_;
  AppendElement(body_, open_groups_, "</g>");
}

std::string SvgWriter::Finish() const {
  FM_DEMAND(open_groups_ == 0, "SVG document finished with a group still open");
  const std::string w = Px(width_);
  const std::string h = Px(height_);
  return Cat({"<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n",
              "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"", w,
              "\" height=\"", h, "\" viewBox=\"0 0 ", w, " ", h, "\">\n", body_, "</svg>\n"});
}

std::string XmlEscape(std::string_view text) {
  std::string escaped;
  escaped.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': escaped += "&amp;"; break;
      case '<': escaped += "&lt;"; break;
      case '>': escaped += "&gt;"; break;
      case '"': escaped += "&quot;"; break;
      case '\'': escaped += "&apos;"; break;
      case '\t':
      case '\n':
      case '\r': escaped += c; break;
      default:
        // XML 1.0 cannot carry other control characters, not even as references; U+FFFD
        // keeps the document well-formed and shows that something was there.
        if (static_cast<unsigned char>(c) < 0x20) {
          escaped += "\uFFFD";
        } else {
          escaped += c;
        }
    }
  }
  return escaped;
}

}  // namespace finemotion::io
