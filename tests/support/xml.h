#pragma once
// Test support: read an SVG (or any XML) document back with tinyxml2, a reader independent
// of our writer, and find its elements.

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace finemotion::test_support {

// Parses `text`; a malformed document fails the calling test (and prints the document).
inline std::unique_ptr<tinyxml2::XMLDocument> ParseXml(const std::string& text) {
  auto document = std::make_unique<tinyxml2::XMLDocument>();
  const tinyxml2::XMLError error = document->Parse(text.c_str(), text.size());
  EXPECT_EQ(error, tinyxml2::XML_SUCCESS) << document->ErrorStr() << "\n" << text;
  return document;
}

inline void CollectElements(const tinyxml2::XMLElement* parent, std::string_view name,
                            std::vector<const tinyxml2::XMLElement*>& found) {
  for (const auto* child = parent->FirstChildElement(); child != nullptr;
       child = child->NextSiblingElement()) {
    if (name == child->Name()) found.push_back(child);
    CollectElements(child, name, found);
  }
}

// Every element called `name` below the root, in document order.
inline std::vector<const tinyxml2::XMLElement*> Elements(const tinyxml2::XMLDocument& document,
                                                         std::string_view name) {
  std::vector<const tinyxml2::XMLElement*> found;
  if (document.RootElement() != nullptr) CollectElements(document.RootElement(), name, found);
  return found;
}

}  // namespace finemotion::test_support
