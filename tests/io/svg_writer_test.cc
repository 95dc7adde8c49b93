#include "io/svg_writer.h"

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "tests/support/xml.h"

namespace finemotion::io {
namespace {

using test_support::Elements;
using test_support::ParseXml;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::string_view kSvgNamespace = "http://www.w3.org/2000/svg";

std::string AttributeOf(const tinyxml2::XMLElement* element, const char* name) {
  const char* value = element->Attribute(name);
  return value == nullptr ? std::string("<absent>") : std::string(value);
}

TEST(SvgWriterTest, DocumentIsStandaloneSvg11) {
  SvgWriter svg(640, 480);
  EXPECT_EQ(svg.width(), 640);
  EXPECT_EQ(svg.height(), 480);
  const std::string text = svg.Finish();
  EXPECT_EQ(text.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n", 0), 0u);
  const auto document = ParseXml(text);
  const tinyxml2::XMLElement* root = document->RootElement();
  ASSERT_NE(root, nullptr);
  EXPECT_STREQ(root->Name(), "svg");
  EXPECT_EQ(AttributeOf(root, "xmlns"), kSvgNamespace);
  EXPECT_EQ(AttributeOf(root, "version"), "1.1");
  EXPECT_EQ(AttributeOf(root, "width"), "640");
  EXPECT_EQ(AttributeOf(root, "height"), "480");
  EXPECT_EQ(AttributeOf(root, "viewBox"), "0 0 640 480");
}

TEST(SvgWriterTest, FractionalCanvasSize) {
  const auto document = ParseXml(SvgWriter(100.5, 20.25).Finish());
  EXPECT_EQ(AttributeOf(document->RootElement(), "viewBox"), "0 0 100.5 20.25");
}

TEST(SvgWriterTest, EveryElementKindIsWellFormed) {
  SvgWriter svg(200, 100);
  const SvgStyle style{.stroke = "#1f77b4", .stroke_width = 1.5};
  svg.Title("all kinds");
  svg.BeginGroup("shapes");
  svg.Line(0, 0, 10, 10, style);
  svg.Polyline({{0, 0}, {5, 5}, {10, 0}}, style);
  svg.Polygon({{0, 0}, {5, 5}, {10, 0}}, style);
  svg.Rect(1, 2, 3, 4, style);
  svg.Circle(50, 50, 5, style);
  svg.Text(10, 20, "label");
  svg.EndGroup();
  const auto document = ParseXml(svg.Finish());
  for (const char* name : {"title", "g", "line", "polyline", "polygon", "rect", "circle", "text"}) {
    EXPECT_EQ(Elements(*document, name).size(), 1u) << name;
  }
  // The drawing elements sit inside the group.
  const tinyxml2::XMLElement* group = Elements(*document, "g").front();
  EXPECT_EQ(AttributeOf(group, "id"), "shapes");
  EXPECT_NE(group->FirstChildElement("circle"), nullptr);
}

TEST(SvgWriterTest, XmlEscapeReplacesTheFiveSpecialCharacters) {
  EXPECT_EQ(XmlEscape("a<b & \"c\" 'd' > e"), "a&lt;b &amp; &quot;c&quot; &apos;d&apos; &gt; e");
  EXPECT_EQ(XmlEscape("plain \u00b5m"), "plain \u00b5m");
  EXPECT_EQ(XmlEscape("&amp;"), "&amp;amp;");
  EXPECT_EQ(XmlEscape("tab\tnew\nline\r"), "tab\tnew\nline\r");
}

TEST(SvgWriterTest, EscapedTextReadsBackExactly) {
  const std::vector<std::string> texts = {"a<b & \"c\"", "it's > 3", "&amp; stays literal",
                                          "c_r [\u00b5m], 16.7\u00b0"};
  SvgWriter svg(100, 100);
  for (const std::string& text : texts) svg.Text(0, 10, text);
  svg.Title("title <&> \"q\"");
  svg.BeginGroup("id with \"quotes\" & <brackets>");
  svg.EndGroup();
  const auto document = ParseXml(svg.Finish());

  const auto text_elements = Elements(*document, "text");
  ASSERT_EQ(text_elements.size(), texts.size());
  for (std::size_t i = 0; i < texts.size(); ++i) {
    ASSERT_NE(text_elements[i]->GetText(), nullptr);
    EXPECT_EQ(std::string(text_elements[i]->GetText()), texts[i]);
  }
  EXPECT_STREQ(Elements(*document, "title").front()->GetText(), "title <&> \"q\"");
  EXPECT_EQ(AttributeOf(Elements(*document, "g").front(), "id"), "id with \"quotes\" & <brackets>");
}

// XML 1.0 cannot hold most control characters at all; they must not break the document.
TEST(SvgWriterTest, ControlCharactersKeepTheDocumentWellFormed) {
  SvgWriter svg(100, 100);
  svg.Text(0, 10,
           std::string("a\x01"
                       "b\x1f"
                       "c",
                       5));
  const auto document = ParseXml(svg.Finish());
  EXPECT_STREQ(Elements(*document, "text").front()->GetText(), "a\uFFFDb\uFFFDc");
}

TEST(SvgWriterTest, TitleIsTheFirstChildOfTheRoot) {
  SvgWriter svg(100, 100);
  svg.Line(0, 0, 1, 1, {});
  svg.Title("named late");
  const auto document = ParseXml(svg.Finish());
  const tinyxml2::XMLElement* first = document->RootElement()->FirstChildElement();
  ASSERT_NE(first, nullptr);
  EXPECT_STREQ(first->Name(), "title");
  EXPECT_STREQ(first->GetText(), "named late");
}

TEST(SvgWriterTest, TitleInsideAGroupNamesTheGroup) {
  SvgWriter svg(100, 100);
  svg.BeginGroup("g1");
  svg.Title("group name");
  svg.EndGroup();
  const auto document = ParseXml(svg.Finish());
  const tinyxml2::XMLElement* group = Elements(*document, "g").front();
  ASSERT_NE(group->FirstChildElement("title"), nullptr);
  EXPECT_STREQ(group->FirstChildElement("title")->GetText(), "group name");
}

TEST(SvgWriterTest, NumbersAreCompact) {
  SvgWriter svg(100, 100);
  svg.Line(0.1234567, 10.0, -0.0001, 2.5, {});
  svg.Line(1e6, -12.3456, 0.0126, 99.9999, {});
  svg.Polyline({{0, 0}, {1.5, 2.0}}, {});
  const auto document = ParseXml(svg.Finish());
  const auto lines = Elements(*document, "line");
  EXPECT_EQ(AttributeOf(lines[0], "x1"), "0.123");
  EXPECT_EQ(AttributeOf(lines[0], "y1"), "10");
  EXPECT_EQ(AttributeOf(lines[0], "x2"), "0");  // -0.0001 rounds to zero, shown unsigned
  EXPECT_EQ(AttributeOf(lines[0], "y2"), "2.5");
  EXPECT_EQ(AttributeOf(lines[1], "x1"), "1000000");
  EXPECT_EQ(AttributeOf(lines[1], "y1"), "-12.346");
  EXPECT_EQ(AttributeOf(lines[1], "x2"), "0.013");
  EXPECT_EQ(AttributeOf(lines[1], "y2"), "100");
  EXPECT_EQ(AttributeOf(Elements(*document, "polyline").front(), "points"), "0,0 1.5,2");
}

TEST(SvgWriterTest, StyleAttributes) {
  SvgWriter svg(100, 100);
  svg.Rect(0, 0, 10, 10,
           {.stroke = "black",
            .stroke_width = 2,
            .fill = "#ff0000",
            .fill_opacity = 0.25,
            .dash = "4 2"});
  svg.Rect(0, 0, 10, 10, {.fill = "blue"});
  const auto document = ParseXml(svg.Finish());
  const auto rects = Elements(*document, "rect");
  EXPECT_EQ(AttributeOf(rects[0], "stroke"), "black");
  EXPECT_EQ(AttributeOf(rects[0], "stroke-width"), "2");
  EXPECT_EQ(AttributeOf(rects[0], "stroke-dasharray"), "4 2");
  EXPECT_EQ(AttributeOf(rects[0], "fill"), "#ff0000");
  EXPECT_EQ(AttributeOf(rects[0], "fill-opacity"), "0.25");
  // Defaults are not spelled out; an unstroked shape carries no stroke width.
  EXPECT_EQ(AttributeOf(rects[1], "stroke"), "none");
  EXPECT_EQ(AttributeOf(rects[1], "stroke-width"), "<absent>");
  EXPECT_EQ(AttributeOf(rects[1], "fill-opacity"), "<absent>");
  EXPECT_EQ(AttributeOf(rects[1], "fill"), "blue");
}

TEST(SvgWriterTest, TextAttributes) {
  SvgWriter svg(100, 100);
  svg.Text(10, 20, "rotated", {.size = 13, .anchor = "middle", .rotate_deg = -90});
  svg.Text(5, 6, "bold", {.fill = "#333333", .bold = true});
  const auto document = ParseXml(svg.Finish());
  const auto texts = Elements(*document, "text");
  EXPECT_EQ(AttributeOf(texts[0], "font-family"), "sans-serif");
  EXPECT_EQ(AttributeOf(texts[0], "font-size"), "13");
  EXPECT_EQ(AttributeOf(texts[0], "text-anchor"), "middle");
  EXPECT_EQ(AttributeOf(texts[0], "transform"), "rotate(-90 10 20)");
  EXPECT_EQ(AttributeOf(texts[0], "font-weight"), "<absent>");
  EXPECT_EQ(AttributeOf(texts[1], "transform"), "<absent>");
  EXPECT_EQ(AttributeOf(texts[1], "font-weight"), "bold");
  EXPECT_EQ(AttributeOf(texts[1], "fill"), "#333333");
  EXPECT_EQ(AttributeOf(texts[1], "text-anchor"), "start");
}

TEST(SvgWriterTest, ClipGroupsReferenceTheirRectangles) {
  SvgWriter svg(200, 100);
  const std::string first = svg.DefineClipRect(10, 20, 30, 40);
  const std::string second = svg.DefineClipRect(0, 0, 5, 5);
  EXPECT_NE(first, second);
  svg.BeginClipGroup(first);
  svg.Circle(1, 2, 3, {});
  svg.EndGroup();
  const auto document = ParseXml(svg.Finish());

  const tinyxml2::XMLElement* clip = nullptr;
  for (const auto* element : Elements(*document, "clipPath")) {
    if (AttributeOf(element, "id") == first) clip = element;
  }
  ASSERT_NE(clip, nullptr);
  const tinyxml2::XMLElement* rect = clip->FirstChildElement("rect");
  ASSERT_NE(rect, nullptr);
  EXPECT_EQ(AttributeOf(rect, "x"), "10");
  EXPECT_EQ(AttributeOf(rect, "y"), "20");
  EXPECT_EQ(AttributeOf(rect, "width"), "30");
  EXPECT_EQ(AttributeOf(rect, "height"), "40");

  const tinyxml2::XMLElement* group = Elements(*document, "g").front();
  EXPECT_EQ(AttributeOf(group, "clip-path"), "url(#" + first + ")");
  EXPECT_NE(group->FirstChildElement("circle"), nullptr);
}

TEST(SvgWriterTest, UnbalancedGroupsAreAnInternalError) {
  SvgWriter svg(100, 100);
  EXPECT_THROW(svg.EndGroup(), std::logic_error);
  svg.BeginGroup();
  svg.BeginGroup("inner");
  svg.EndGroup();
  EXPECT_THROW(svg.Finish(), std::logic_error);
  svg.EndGroup();
  const auto document = ParseXml(svg.Finish());
  EXPECT_EQ(Elements(*document, "g").size(), 2u);
}

TEST(SvgWriterTest, NonFiniteNumbersAreAnInternalError) {
  SvgWriter svg(100, 100);
  EXPECT_THROW(svg.Line(kNaN, 0, 1, 1, {}), std::logic_error);
  EXPECT_THROW(svg.Line(0, 0, 1, kInf, {}), std::logic_error);
  EXPECT_THROW(svg.Polyline({{0, 0}, {kNaN, 1}}, {}), std::logic_error);
  EXPECT_THROW(svg.Polygon({{0, 0}, {1, -kInf}, {2, 2}}, {}), std::logic_error);
  EXPECT_THROW(svg.Rect(0, kNaN, 1, 1, {}), std::logic_error);
  EXPECT_THROW(svg.Circle(0, 0, kNaN, {}), std::logic_error);
  EXPECT_THROW(svg.Text(kInf, 0, "x"), std::logic_error);
  EXPECT_THROW(svg.Text(0, 0, "x", {.size = kNaN}), std::logic_error);
  EXPECT_THROW(svg.Line(0, 0, 1, 1, {.stroke = "black", .stroke_width = kNaN}), std::logic_error);
  EXPECT_THROW(svg.DefineClipRect(0, 0, kNaN, 1), std::logic_error);
  EXPECT_THROW(SvgWriter(kNaN, 100), std::logic_error);
  // Nothing of the rejected elements reached the document.
  EXPECT_EQ(svg.Finish().find("nan"), std::string::npos);
  EXPECT_EQ(svg.Finish().find("inf"), std::string::npos);
}

TEST(SvgWriterTest, InvalidShapesAreAnInternalError) {
  SvgWriter svg(100, 100);
  EXPECT_THROW(svg.Rect(0, 0, -1, 1, {}), std::logic_error);
  EXPECT_THROW(svg.Circle(0, 0, -1, {}), std::logic_error);
  EXPECT_THROW(svg.Text(0, 0, "x", {.anchor = "left"}), std::logic_error);
  EXPECT_THROW(svg.Rect(0, 0, 1, 1, {.fill_opacity = 1.5}), std::logic_error);
  EXPECT_THROW(SvgWriter(0, 100), std::logic_error);
  EXPECT_THROW(SvgWriter(100, -1), std::logic_error);
}

}  // namespace
}  // namespace finemotion::io
