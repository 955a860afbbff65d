#include "pssm/Common/Exceptions.h"

#include <gtest/gtest.h>

namespace pssm {

TEST(Exceptions, IssueFormatNamesFileAndLine) {
  EXPECT_EQ((ParseIssue{"params.xml", 7, "pad", "bad value"}.format()), "params.xml:7: bad value");
  EXPECT_EQ((ParseIssue{"params.xml", 0, "pad", "missing"}.format()), "params.xml: missing");
  EXPECT_EQ((ParseIssue{"", 0, "pad", "bad override"}.format()), "bad override");
}

TEST(Exceptions, ParseErrorJoinsAllIssuesOnePerLine) {
  ParseError e({{"a.xml", 3, "x", "first"}, {"a.xml", 9, "y", "second"}});
  EXPECT_STREQ(e.what(), "a.xml:3: first\na.xml:9: second");
  ASSERT_EQ(e.issues().size(), 2u);
  EXPECT_EQ(e.file(), "a.xml");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.key(), "x");
  EXPECT_EQ(e.issues()[1].key, "y");
}

TEST(Exceptions, SingleIssueConstructor) {
  ParseError e("b.xml", 12, "inputs", "no such file");
  EXPECT_STREQ(e.what(), "b.xml:12: no such file");
  EXPECT_EQ(e.line(), 12);
  EXPECT_EQ(e.key(), "inputs");
}

TEST(Exceptions, EmptyIssueListStillDescribesItself) {
  ParseError e(std::vector<ParseIssue>{});
  ASSERT_EQ(e.issues().size(), 1u);
  EXPECT_EQ(e.issues()[0].message, "unknown parse error");
}

TEST(Exceptions, HierarchyDerivesFromError) {
  EXPECT_THROW(throw InvalidArgument("x"), Error);
  EXPECT_THROW(throw ParseError("f", 1, "k", "m"), Error);
  EXPECT_THROW(throw IOError("x"), Error);
  EXPECT_THROW(throw NumericalError("x"), Error);
  EXPECT_THROW(throw NumericalError("x"), std::runtime_error);
}

TEST(Exceptions, ExitCodeMapping) {
  EXPECT_EQ(exitCodeFor(InvalidArgument("x")), 2);
  EXPECT_EQ(exitCodeFor(ParseError("f", 1, "k", "m")), 2);
  EXPECT_EQ(exitCodeFor(IOError("x")), 2);
  EXPECT_EQ(exitCodeFor(NumericalError("x")), 1);
  EXPECT_EQ(exitCodeFor(Error("x")), 1);
  EXPECT_EQ(exitCodeFor(std::runtime_error("x")), 1);
  EXPECT_EQ(exitCodeFor(std::bad_alloc()), 1);
}

}  // namespace pssm
