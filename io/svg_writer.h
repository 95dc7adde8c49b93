#pragma once
// A small SVG 1.1 document builder: the figures finemotion draws (zone maps, contact
// sketches, traces) are lines, polylines, polygons, circles and text. Coordinates are in
// pixels, y down, as in SVG. Every number is demanded finite; text is XML-escaped.

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

namespace finemotion::io {

struct SvgStyle {
  std::string stroke = "none";  // colour, e.g. "#1f77b4" or "black"
  double stroke_width = 1.0;    // px
  std::string fill = "none";
  double fill_opacity = 1.0;
  std::string dash{};  // stroke-dasharray, e.g. "4 2"; empty = solid
};

struct SvgTextStyle {
  double size = 12.0;            // px
  std::string anchor = "start";  // start | middle | end
  std::string fill = "black";
  double rotate_deg = 0.0;  // rotation about the anchor point, clockwise
  bool bold = false;
};

class SvgWriter {
 public:
  SvgWriter(double width_px, double height_px);

  void Title(std::string_view text);  // <title>: what a viewer shows as the name
  void Line(double x1, double y1, double x2, double y2, const SvgStyle& style);
  void Polyline(const std::vector<Eigen::Vector2d>& points, const SvgStyle& style);
  void Polygon(const std::vector<Eigen::Vector2d>& points, const SvgStyle& style);
  void Rect(double x, double y, double width, double height, const SvgStyle& style);
  void Circle(double cx, double cy, double radius, const SvgStyle& style);
  void Text(double x, double y, std::string_view text, const SvgTextStyle& style = {});
  void BeginGroup(std::string_view id = {});
  // Defines a clip rectangle (a <clipPath>) and returns its id, unique in this document, for
  // BeginClipGroup.
  std::string DefineClipRect(double x, double y, double width, double height);
  // Opens a group whose contents are clipped to the rectangle `clip_id` from DefineClipRect.
  void BeginClipGroup(std::string_view clip_id);
  void EndGroup();  // closes BeginGroup or BeginClipGroup

  // The complete document (XML declaration, <svg> root with width, height and viewBox).
  // Demands every group closed.
  std::string Finish() const;

  double width() const { return width_; }
  double height() const { return height_; }

 private:
  double width_;
  double height_;
  int open_groups_ = 0;
  int clip_rects_ = 0;  // clip rectangles defined so far; numbers their ids
  std::string body_;
};

// Escapes &, <, >, " and ' for XML text and attribute values.
std::string XmlEscape(std::string_view text);

}  // namespace finemotion::io
