// Tabs in YAML indentation: yaml::checkIndentation refuses a tab among a line's leading white space with a
// located `file:line:col: tab used for indentation (YAML forbids tabs; use spaces)` error, and accepts the
// tabs YAML allows (inside values, between a key and its value, in comments, in block scalar content, on
// continuation lines of flow collections and quoted scalars). loadYamlFile and loadCase report it.
#include "sph/case/Case.hpp"
#include "sph/formats/YamlSchema.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace sph;
namespace fs = std::filesystem;

namespace {

const char* const kMessage = "tab used for indentation (YAML forbids tabs; use spaces)";

yaml::Errors check(const std::string& text) {
  yaml::Errors errors;
  const bool ok = yaml::checkIndentation(text, "f.yaml", errors);
  EXPECT_EQ(ok, errors.empty());
  return errors;
}

// Exactly one error, at line:col, with the usual rendering.
void expectTabAt(const std::string& text, int line, int col) {
  const auto errors = check(text);
  ASSERT_EQ(errors.size(), 1u) << text;
  EXPECT_EQ(errors[0].where().line, line) << text;
  EXPECT_EQ(errors[0].where().column, col) << text;
  EXPECT_EQ(std::string(errors[0].what()),
            "f.yaml:" + std::to_string(line) + ":" + std::to_string(col) + ": " + kMessage);
}

void expectAccepted(const std::string& text) {
  const auto errors = check(text);
  EXPECT_TRUE(errors.empty()) << text << (errors.empty() ? "" : errors[0].what());
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::path(SPH_BINARY_DIR) / "test-tmp" / "YamlTabTest" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string readText(const fs::path& p) {
  std::stringstream s;
  s << std::ifstream(p).rdbuf();
  return s.str();
}

// A copy of tests/data/cases/base whose controlDict.yaml is `prefix` + the original.
fs::path baseCaseWithControlPrefix(const std::string& name, const std::string& prefix) {
  const fs::path dst = scratch(name) / "case";
  fs::copy(fs::path(SPH_SOURCE_DIR) / "tests/data/cases/base", dst, fs::copy_options::recursive);
  const fs::path control = dst / "system" / "controlDict.yaml";
  const std::string text = prefix + readText(control);
  std::ofstream(control) << text;
  return dst;
}

} // namespace

TEST(YamlTabTest, TabIndentedLineRefusedAtItsLineAndColumn) {
  expectTabAt("a:\n  b: 1\n\tc: 2\n", 3, 1);
  expectTabAt("a:\n  \tb: 1\n", 2, 3);   // a tab after spaces is still indentation
  expectTabAt("a:\n  b:\n  \t - 1\n", 3, 3);
  expectTabAt("a:\n\t\tb: 1\n", 2, 1);   // the first tab of the line
  expectTabAt("a: 1\n  # c\n\t- x\n", 3, 1);
}

TEST(YamlTabTest, LeadingTabOnFirstLineRefused) {
  expectTabAt("\tapplication: operators\ndimension: 2\n", 1, 1);
  expectTabAt("\xEF\xBB\xBF\tapplication: operators\r\n", 1, 1); // byte order mark and CRLF
}

TEST(YamlTabTest, EveryTabIndentedLineReported) {
  const auto errors = check("a:\n\tb: 1\n\tc: 2\nd: 3\n");
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0].where().line, 2);
  EXPECT_EQ(errors[1].where().line, 3);
}

TEST(YamlTabTest, TabInsideValueOrCommentAccepted) {
  expectAccepted("a: x\tb\n");               // inside a plain scalar
  expectAccepted("a:\t1\nb: [1,\t2]\n");     // separation after the key / inside a flow list
  expectAccepted("a: \"x\ty\"\nb: 'x\ty'\n");
  expectAccepted("a: 1 # note\twith a tab\n");
  expectAccepted("\t# a comment line indented with a tab\na: 1\n");
  expectAccepted("a: 1\n\t\n  \t \nb: 2\n"); // whitespace-only lines
  expectAccepted("a: 1\n");
  expectAccepted("");
}

TEST(YamlTabTest, BlockScalarContentMayHoldTabs) {
  expectAccepted("a: |\n  x\n  \ty\nb: 2\n");
  expectAccepted("a: >-\n    x\n\n    \ty\n");
  expectAccepted("- |2\n  \tx\n");
  expectAccepted("a:\n  - key: !!str |  # comment\n      \tx\n");
  // The block scalar ends at a line indented no more than its key: tabs there are indentation again.
  expectTabAt("a: |\n  x\nb:\n\tc: 1\n", 4, 1);
  expectTabAt("a: |\n\tx\n", 2, 1); // no content line: the tab indents the scalar itself
  // '|' inside a plain or quoted scalar is no block scalar header.
  expectTabAt("a: x |\n\tb: 1\n", 2, 1);
  expectTabAt("a: \"x |\"\n\tb: 1\n", 2, 1);
}

TEST(YamlTabTest, FlowAndQuotedContinuationLinesMayHoldTabs) {
  expectAccepted("a: [1,\n\t2]\n");
  expectAccepted("a: {x: 1,\n\ty: 2}\n");
  expectAccepted("a: \"x\n\ty\"\n");
  expectAccepted("a: 'it''s\n\tcontinued'\n");
  // Once the flow collection / quote is closed, block indentation rules are back.
  expectTabAt("a: [1,\n  2]\n\tb: 1\n", 3, 1);
  // An apostrophe inside a plain scalar opens no quote.
  expectTabAt("title: it's fine\nb:\n\tc: 1\n", 3, 1);
}

TEST(YamlTabTest, LoadYamlFileRefusesTabIndentation) {
  const fs::path d = scratch("load");
  const std::string bad = (d / "bad.yaml").string();
  std::ofstream(bad) << "a:\n  b: 1\n\tc: 2\n";
  yaml::Errors errors;
  EXPECT_FALSE(yaml::loadYamlFile(bad, errors).has_value());
  ASSERT_EQ(errors.size(), 1u); // the tab error only, no YAML syntax error after it
  EXPECT_EQ(std::string(errors[0].what()), bad + ":3:1: " + kMessage);

  const std::string good = (d / "good.yaml").string();
  std::ofstream(good) << "\t# note\na: x\ty # c\td\nb: |\n  \tz\n";
  errors.clear();
  const auto doc = yaml::loadYamlFile(good, errors);
  ASSERT_TRUE(doc.has_value());
  EXPECT_TRUE(errors.empty());
  // (only through libsph: the tests do not link yaml-cpp, whose Node accessors need its symbols)
  EXPECT_EQ(yaml::describeNode(*doc), "a mapping");
}

TEST(YamlTabTest, CaseWithTabIndentedControlDictRefused) {
  const fs::path dir = baseCaseWithControlPrefix("tabCase", "\t");
  try {
    loadCase(dir.string());
    FAIL() << "case with a tab-indented controlDict loaded";
  } catch (const UserErrors& e) {
    ASSERT_EQ(e.errors().size(), 1u) << e.what();
    const std::string what = e.errors()[0].what();
    EXPECT_NE(what.find("controlDict.yaml:1:1:"), std::string::npos) << what;
    EXPECT_EQ(what, (dir / "system" / "controlDict.yaml").string() + ":1:1: " + kMessage);
  }
}

TEST(YamlTabTest, CaseWithTabBeforeCommentLoads) {
  // A comment line may start with a tab (YAML allows it), as may the first line of a shipped controlDict.
  const fs::path dir = baseCaseWithControlPrefix("tabComment", "\t# a comment after a tab\n");
  EXPECT_NO_THROW(loadCase(dir.string()));
}
