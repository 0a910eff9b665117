#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "mmprint/gcode/interpreter.hpp"
#include "mmprint/gcode/lexer.hpp"

using namespace mmprint::gcode;

namespace {

Block lex_ok(std::string_view line) {
  Block b;
  LexError e;
  EXPECT_TRUE(lex_line(line, b, e, &is_opaque)) << line << " -> " << e.column << ": " << e.message;
  return b;
}

LexError lex_bad(std::string_view line) {
  Block b;
  LexError e;
  EXPECT_FALSE(lex_line(line, b, e, &is_opaque)) << line;
  return e;
}

std::string with_checksum(const std::string& s) {
  unsigned sum = 0;
  for (char c : s) sum ^= static_cast<unsigned char>(c);
  return s + "*" + std::to_string(sum);
}

}  // namespace

TEST(Lexer, WordsWithoutSpaces) {
  const Block b = lex_ok("G1X10Y5E.4");
  ASSERT_EQ(b.command_count, 1);
  EXPECT_EQ(b.commands[0].letter, 'G');
  EXPECT_EQ(b.commands[0].code, 1);
  EXPECT_EQ(b.value('X'), 10.0);
  EXPECT_EQ(b.value('Y'), 5.0);
  EXPECT_EQ(b.value('E'), 0.4);
  EXPECT_EQ(b.column('X'), 3u);
  EXPECT_EQ(b.column('E'), 8u);
}

TEST(Lexer, CaseInsensitiveAndSpacesInsideWords) {
  const Block b = lex_ok("g1 x 1.5\ty-2 f\t300");
  EXPECT_EQ(b.commands[0].letter, 'G');
  EXPECT_EQ(b.value('X'), 1.5);
  EXPECT_EQ(b.value('Y'), -2.0);
  EXPECT_EQ(b.value('F'), 300.0);
}

TEST(Lexer, NumberForms) {
  EXPECT_EQ(lex_ok("G1 X+5").value('X'), 5.0);
  EXPECT_EQ(lex_ok("G1 X.5").value('X'), 0.5);
  EXPECT_EQ(lex_ok("G1 X5.").value('X'), 5.0);
  EXPECT_EQ(lex_ok("G1 X-.5").value('X'), -0.5);
  EXPECT_EQ(lex_ok("G1 X007.250").value('X'), 7.25);
  // Correctly rounded, on the fast path and past it.
  EXPECT_EQ(lex_ok("G1 X0.1").value('X'), 0.1);
  EXPECT_EQ(lex_ok("G1 X123.456789").value('X'), std::strtod("123.456789", nullptr));
  EXPECT_EQ(lex_ok("G1 X3.14159265358979323846264").value('X'),
            std::strtod("3.14159265358979323846264", nullptr));
  EXPECT_EQ(lex_ok("G1 X98765432109876543210").value('X'),
            std::strtod("98765432109876543210", nullptr));
  // G-code has no exponent: 1e5 is X1 then E5.
  const Block b = lex_ok("G1 X1e5");
  EXPECT_EQ(b.value('X'), 1.0);
  EXPECT_EQ(b.value('E'), 5.0);
}

TEST(Lexer, Comments) {
  Block b = lex_ok("G1 X1 ; move (not a paren comment)");
  EXPECT_EQ(b.comment, " move (not a paren comment)");
  b = lex_ok("G1 (inline) X2 (another) Y3");
  EXPECT_EQ(b.value('X'), 2.0);
  EXPECT_EQ(b.value('Y'), 3.0);
  b = lex_ok(";LAYER:12");
  EXPECT_EQ(b.command_count, 0);
  EXPECT_EQ(b.comment, "LAYER:12");
  b = lex_ok("; Température de la buse: 215 °C");  // UTF-8 in comments is text
  EXPECT_TRUE(b.empty());
  EXPECT_TRUE(lex_ok("").empty());
  EXPECT_TRUE(lex_ok(" \t ").empty());
}

TEST(Lexer, LineNumbersAndChecksums) {
  const std::string line = with_checksum("N12 G1 X10 Y20");
  Block b = lex_ok(line);
  EXPECT_EQ(b.line_number, 12);
  EXPECT_TRUE(b.has_checksum);
  EXPECT_EQ(b.value('Y'), 20.0);
  const std::string commented = line + " ; comment after the checksum";  // b views into it
  b = lex_ok(commented);
  EXPECT_EQ(b.comment, " comment after the checksum");

  std::string wrong = "N12 G1 X10 Y21*" + line.substr(line.find('*') + 1);
  LexError e = lex_bad(wrong);
  EXPECT_EQ(e.column, wrong.find('*') + 1);
  EXPECT_NE(e.message.find("checksum mismatch"), std::string::npos) << e.message;
  e = lex_bad("N1 G1 X1*");
  EXPECT_NE(e.message.find("bad checksum"), std::string::npos);
  e = lex_bad("N1 G1 X1*12 Y3");
  EXPECT_NE(e.message.find("bad checksum"), std::string::npos);
}

TEST(Lexer, PercentDelimiter) {
  EXPECT_TRUE(lex_ok("%").percent);
  EXPECT_TRUE(lex_ok("% ; program start").percent);
  EXPECT_NE(lex_bad("G1 X1 %").message.find("'%'"), std::string::npos);
}

TEST(Lexer, CommandsAndParameters) {
  Block b = lex_ok("M104 S215 T0");  // T after an M code is a parameter
  ASSERT_EQ(b.command_count, 1);
  EXPECT_EQ(b.value('T'), 0.0);
  EXPECT_TRUE(b.has('T'));
  b = lex_ok("T1");
  EXPECT_EQ(b.commands[0].letter, 'T');
  EXPECT_EQ(b.commands[0].code, 1);
  b = lex_ok("G21 G90 G1 X1");
  EXPECT_EQ(b.command_count, 3);
  b = lex_ok("G1.0 X1");  // .0 is no sub-code
  EXPECT_EQ(b.commands[0].sub, -1);
  b = lex_ok("M862.3 P \"MK3S\"");  // opaque: kept as text
  EXPECT_EQ(b.commands[0].sub, 3);
  EXPECT_EQ(b.text, "P \"MK3S\"");
  b = lex_ok("M115 U3.10.1 ; version");
  EXPECT_EQ(b.text, "U3.10.1");
  EXPECT_EQ(b.comment, " version");
  b = lex_ok("M117 Printing layer 3; of 40");
  EXPECT_EQ(b.text, "Printing layer 3");
  b = lex_ok("G28 X Y");  // flags
  EXPECT_EQ(b.flags, (1u << ('X' - 'A')) | (1u << ('Y' - 'A')));
  b = lex_ok("G1 X0 Y{machine_depth}");
  EXPECT_FALSE(b.has('Y'));
  EXPECT_EQ(b.placeholders, 1u << ('Y' - 'A'));
  EXPECT_EQ(b.column('Y'), 7u);
}

TEST(Lexer, BadNumbers) {
  LexError e = lex_bad("G1 X1.2.3");
  EXPECT_EQ(e.column, 4u);
  EXPECT_EQ(e.message, "bad number for X: '1.2.3'");
  e = lex_bad("G1 X1-2");
  EXPECT_EQ(e.message, "bad number for X: '1-2'");
  e = lex_bad("G1 X#5");
  EXPECT_EQ(e.message, "X needs a number, found '#'");
  e = lex_bad("G1 Xnan");
  EXPECT_NE(e.message.find("NaN or Inf"), std::string::npos);
  e = lex_bad("G1 Y10 X inf");
  EXPECT_EQ(e.column, 8u);
  EXPECT_NE(e.message.find("NaN or Inf"), std::string::npos);
  e = lex_bad("G1 X1" + std::string(400, '0'));
  EXPECT_NE(e.message.find("out of range"), std::string::npos);
  e = lex_bad("G1 X- Y1");
  EXPECT_EQ(e.message, "X needs a number, found '-'");
  e = lex_bad("G X1");
  EXPECT_EQ(e.message, "G needs a code number, found 'X'");
  e = lex_bad("G1.2.3");
  EXPECT_NE(e.message.find("bad code"), std::string::npos);
  e = lex_bad("G1 X1 X2");
  EXPECT_EQ(e.column, 7u);
  EXPECT_EQ(e.message, "X is given twice on one line");
}

TEST(Lexer, BadBytes) {
  LexError e = lex_bad(std::string("G1 X1\0Y2", 8));
  EXPECT_EQ(e.column, 6u);
  EXPECT_EQ(e.message, "binary byte 0x00 in the line");
  e = lex_bad("G1 X1 \xC3\xA9");
  EXPECT_NE(e.message.find("non-ASCII"), std::string::npos);
  e = lex_bad("G1 X1\rG1 X2");
  EXPECT_NE(e.message.find("carriage return"), std::string::npos);
  e = lex_bad("; comment \x01 with a control byte");
  EXPECT_EQ(e.column, 11u);
  e = lex_bad("G1 (unclosed X1");
  EXPECT_EQ(e.column, 4u);
  EXPECT_NE(e.message.find("not closed"), std::string::npos);
  e = lex_bad("G1 X1 @");
  EXPECT_EQ(e.message, "unexpected character '@'");
}
