#include "holdfast/view/svg.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "view/xml_check.hpp"

namespace holdfast {
namespace {

TEST(XmlEscape, EscapesTheFiveSpecialCharacters) {
  EXPECT_EQ(xml_escape("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&apos;");
  EXPECT_EQ(xml_escape("plain"), "plain");
}

TEST(SvgNumber, TrimsZerosAndMapsNonFiniteToZero) {
  EXPECT_EQ(svg_number(1.5), "1.5");
  EXPECT_EQ(svg_number(-0.25), "-0.25");
  EXPECT_EQ(svg_number(3.0), "3");
  EXPECT_EQ(svg_number(2.346, 2), "2.35");
  EXPECT_EQ(svg_number(-0.001, 2), "0");
  EXPECT_EQ(svg_number(120.0, 0), "120");
  EXPECT_EQ(svg_number(std::numeric_limits<double>::quiet_NaN()), "0");
  EXPECT_EQ(svg_number(std::numeric_limits<double>::infinity()), "0");
}

TEST(SvgWriter, WritesAWellFormedNestedDocument) {
  SvgWriter svg(100, 50);
  svg.open("g", {{"class", "outer"}});
  svg.element("rect", {{"class", "box"}, {"x", "1"}, {"title", "a<b"}});
  svg.open("g", {{"class", "inner box"}});
  svg.text_element("text", {{"x", "0"}}, "Q&A <1>");
  svg.title("tip");
  svg.close();
  svg.close();
  const std::string doc = svg.finish();
  const test::XmlCheck check = test::check_xml(doc);
  ASSERT_TRUE(check.ok) << check.error << "\n" << doc;
  EXPECT_EQ(check.count_name("svg"), 1);
  EXPECT_EQ(check.count_name("g"), 2);
  EXPECT_EQ(check.count_class("box"), 2);
  EXPECT_EQ(check.count_class("inner"), 1);
  EXPECT_NE(doc.find("Q&amp;A &lt;1&gt;"), std::string::npos);
  EXPECT_NE(doc.find("width=\"100\" height=\"50\""), std::string::npos);
}

TEST(SvgWriter, UnbalancedGroupsAreProgrammingErrors) {
  SvgWriter svg(10, 10);
  EXPECT_THROW(svg.close(), std::logic_error);
  svg.open("g");
  svg.open("clipPath");
  try {
    (void)svg.finish();
    FAIL() << "finish() with open groups must throw";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("2 element(s) still open, innermost <clipPath>"), std::string::npos)
        << e.what();
  }
}

// The checker itself must reject what is not well-formed, or the SVG tests prove nothing.
TEST(XmlCheck, RejectsMalformedDocuments) {
  EXPECT_TRUE(test::check_xml("<svg><g/></svg>").ok);
  EXPECT_FALSE(test::check_xml("<svg><g></svg>").ok);
  EXPECT_FALSE(test::check_xml("<svg><g></h></svg>").ok);
  EXPECT_FALSE(test::check_xml("<svg a=1></svg>").ok);
  EXPECT_FALSE(test::check_xml("<svg a=\"1\" a=\"2\"></svg>").ok);
  EXPECT_FALSE(test::check_xml("<svg>a & b</svg>").ok);
  EXPECT_FALSE(test::check_xml("<svg></svg><svg></svg>").ok);
  EXPECT_FALSE(test::check_xml("<svg>").ok);
}

}  // namespace
}  // namespace holdfast
