// RAPID's semantics: num is binary32 rounded at every operation, dnum binary64, literals take the
// type of their context, num <-> dnum conversions, DIV and MOD, division by zero, overflow, the
// 80-character strings, 1-based arrays with bound checks, records by value, VAR / PERS / CONST,
// FOR, TEST, the compact IF, optional parameters.
#include <gtest/gtest.h>

#include <cfloat>

#include "rapid/errors.hpp"
#include "rapid_harness.hpp"

namespace contourd::cell::rapid {
namespace {

using testing::errnum;
using testing::module;
using testing::Program;
using testing::run_to_end;

/// Runs `src` to its end; the program must end by returning from main.
TEST(RapidNum, IsBinary32RoundedAtEveryOperation) {
  Program p;
  run_to_end(p, module(R"(
  VAR num third;
  VAR num big;
  VAR num big_plus_one;
  VAR bool num_sum_is_03;
  VAR bool dnum_sum_is_03;
  VAR dnum d01 := 0.1;
  VAR dnum d02 := 0.2;
  VAR dnum dbig := 16777216;
  VAR num literal_big := 16777217;)",
                       R"(
    third := 1 / 3;
    big := 16777216;
    big_plus_one := big + 1;
    num_sum_is_03 := 0.1 + 0.2 = 0.3;
    dnum_sum_is_03 := d01 + d02 = 0.3;
    dbig := dbig + 1;)"));
  EXPECT_EQ(p.num("third"), 1.0f / 3.0f);
  EXPECT_NE(static_cast<double>(p.num("third")), 1.0 / 3.0);
  EXPECT_EQ(p.num("big_plus_one"), 16777216.0f);  // 2^24 + 1 rounds back to 2^24
  EXPECT_EQ(p.num("literal_big"), 16777216.0f);
  // In binary32 0.1 + 0.2 rounds to the same float as 0.3; in binary64 it does not.
  EXPECT_TRUE(p.boolean("num_sum_is_03"));
  EXPECT_FALSE(p.boolean("dnum_sum_is_03"));
  EXPECT_EQ(p.dnum("dbig"), 16777217.0);
  EXPECT_EQ(p.get("third").type(), "num");
  EXPECT_EQ(p.get("dbig").type(), "dnum");
}

TEST(RapidNum, LiteralsTakeTheirContextsType) {
  Program p;
  run_to_end(p, module(R"(
  CONST dnum MAGIC := 826496067;
  CONST num MAGIC_AS_NUM := 826496067;
  CONST dnum U32 := 4294967296;
  VAR dnum wrapped;
  VAR dnum mixed;
  VAR num n := 0.5;)",
                       R"(
    wrapped := (U32 - 1 + 3) MOD U32;
    mixed := n + MAGIC;)"));
  EXPECT_EQ(p.dnum("MAGIC"), 826496067.0);
  EXPECT_EQ(p.num("MAGIC_AS_NUM"), 826496064.0f);  // the nearest binary32
  EXPECT_EQ(p.dnum("wrapped"), 2.0);
  EXPECT_EQ(p.dnum("mixed"), 826496067.5);  // num beside a dnum is widened exactly
}

TEST(RapidNum, DnumToNumKeepsIntegersOrFails) {
  Program p;
  run_to_end(p, module(R"(
  VAR num n;
  VAR num fraction;
  VAR dnum exact := 8388608;
  VAR dnum inexact := 16777217;
  VAR dnum tenth := 0.1;
  VAR num caught;)",
                       R"(
    n := exact;
    fraction := tenth;
    n := inexact;
  ERROR
    caught := ERRNO;
    TRYNEXT;)"));
  EXPECT_EQ(p.num("n"), 8388608.0f);  // unchanged by the failed assignment
  EXPECT_EQ(p.num("fraction"), 0.1f);
  EXPECT_EQ(p.num("caught"), errnum(ErrorCode::ERR_ARGVALERR));
}

TEST(RapidNum, DivAndModNeedIntegers) {
  Program p;
  run_to_end(p, module(R"(
  VAR num q1; VAR num q2; VAR num r1; VAR num r2;
  VAR dnum big_q; VAR dnum big_r;
  VAR dnum bits := 2139095040;
  VAR num errors{3};
  VAR num k := 0;)",
                       R"(
    q1 := 7 DIV 2;
    q2 := -7 DIV 2;
    r1 := 7 MOD 3;
    r2 := -7 MOD 3;
    big_q := bits DIV 8388608;
    big_r := (bits DIV 8388608) MOD 256;
    k := 1;
    q1 := 7.5 DIV 2;
    k := 2;
    q1 := 7 MOD 0;
    k := 3;
    q1 := 7 / 0;
  ERROR
    errors{k} := ERRNO;
    TRYNEXT;)"));
  EXPECT_EQ(p.num("q1"), 3.0f);
  EXPECT_EQ(p.num("q2"), -3.0f);  // towards zero
  EXPECT_EQ(p.num("r1"), 1.0f);
  EXPECT_EQ(p.num("r2"), -1.0f);  // the dividend's sign
  EXPECT_EQ(p.dnum("big_q"), 255.0);
  EXPECT_EQ(p.dnum("big_r"), 255.0);
  const Value& e = p.get("errors");
  EXPECT_EQ(e.element(1)->as_num(), errnum(ErrorCode::ERR_NOTINTVAL));
  EXPECT_EQ(e.element(2)->as_num(), errnum(ErrorCode::ERR_DIVZERO));
  EXPECT_EQ(e.element(3)->as_num(), errnum(ErrorCode::ERR_DIVZERO));
}

TEST(RapidNum, OverflowIsAnError) {
  Program p;
  run_to_end(p, module(R"(
  VAR num big := 3E38;
  VAR dnum huge := 1E308;
  VAR num errors{2};
  VAR num k := 0;)",
                       R"(
    k := 1;
    big := big * 10;
    k := 2;
    huge := huge * 10;
  ERROR
    errors{k} := ERRNO;
    TRYNEXT;)"));
  EXPECT_EQ(p.num("big"), 3e38f);
  EXPECT_EQ(p.get("errors").element(1)->as_num(), errnum(ErrorCode::ERR_NUMOVERFLOW));
  EXPECT_EQ(p.get("errors").element(2)->as_num(), errnum(ErrorCode::ERR_NUMOVERFLOW));
}

TEST(RapidString, HoldsAtMost80Characters) {
  Program p;
  run_to_end(p, module(R"(
  VAR string s40 := "1234567890123456789012345678901234567890";
  VAR string s80;
  VAR string s81 := "unchanged";
  VAR num caught := 0;)",
                       R"(
    s80 := s40 + s40;
    s81 := s80 + "x";
  ERROR
    caught := ERRNO;
    TRYNEXT;)"));
  EXPECT_EQ(p.string("s80").size(), 80u);
  EXPECT_EQ(p.string("s81"), "unchanged");
  EXPECT_EQ(p.num("caught"), errnum(ErrorCode::ERR_STRTOOLONG));
}

TEST(RapidString, EscapesAndComparison) {
  Program p;
  run_to_end(p, module(R"(
  VAR string quoted := "say ""hi"" \\ \41";
  VAR bool same;
  VAR num len;)",
                       R"(
    same := quoted = "say ""hi"" \\ A";
    len := StrLen(quoted);)"));
  EXPECT_EQ(p.string("quoted"), "say \"hi\" \\ A");
  EXPECT_TRUE(p.boolean("same"));
  EXPECT_EQ(p.num("len"), 12.0f);
}

TEST(RapidArray, IsOneBasedWithBoundChecks) {
  Program p;
  run_to_end(p, module(R"(
  VAR num a{3} := [10, 20, 30];
  VAR num m{2, 3} := [[1, 2, 3], [4, 5, 6]];
  VAR num first; VAR num last; VAR num corner; VAR num rows; VAR num cols;
  VAR num errors{3};
  VAR num k := 0;
  VAR num i := 1.5;)",
                       R"(
    first := a{1};
    last := a{3};
    corner := m{2, 3};
    rows := Dim(m, 1);
    cols := Dim(m, 2);
    k := 1;
    first := a{4};
    k := 2;
    a{0} := 1;
    k := 3;
    first := a{i};
  ERROR
    errors{k} := ERRNO;
    TRYNEXT;)"));
  EXPECT_EQ(p.num("first"), 10.0f);
  EXPECT_EQ(p.num("last"), 30.0f);
  EXPECT_EQ(p.num("corner"), 6.0f);
  EXPECT_EQ(p.num("rows"), 2.0f);
  EXPECT_EQ(p.num("cols"), 3.0f);
  const Value& e = p.get("errors");
  EXPECT_EQ(e.element(1)->as_num(), errnum(ErrorCode::ERR_OUTOFBND));
  EXPECT_EQ(e.element(2)->as_num(), errnum(ErrorCode::ERR_OUTOFBND));
  EXPECT_EQ(e.element(3)->as_num(), errnum(ErrorCode::ERR_NOTINTVAL));
}

TEST(RapidRecord, IsCopiedByValueAndPassedByReferenceToVar) {
  Program p;
  run_to_end(p, module(R"(
  VAR pos p1 := [1, 2, 3];
  VAR pos p2;
  VAR pos p3 := [1, 1, 1];
  VAR pos sum;
  VAR pos cross;
  VAR orient q := [1, 0, 0, 0];
  VAR bool equal;
  VAR robtarget t;
  PROC Bump(pos by_value, VAR pos by_ref)
    by_value.x := 100;
    by_ref.x := 100;
  ENDPROC)",
                       R"(
    p2 := p1;
    p2.x := 9;
    Bump p1, p3;
    sum := p1 + [10, 20, 30];
    cross := [1, 0, 0] * [0, 1, 0];
    equal := q = [1, 0, 0, 0];
    t.trans := p1;
    t.rot.q1 := 1;)"));
  EXPECT_EQ(p.get("p1").field("x")->as_num(), 1.0f);
  EXPECT_EQ(p.get("p2").field("x")->as_num(), 9.0f);
  EXPECT_EQ(p.get("p3").field("X")->as_num(), 100.0f);  // component names are case-insensitive
  EXPECT_EQ(p.get("sum").field("z")->as_num(), 33.0f);
  EXPECT_EQ(p.get("cross").field("z")->as_num(), 1.0f);
  EXPECT_TRUE(p.boolean("equal"));
  EXPECT_EQ(p.get("t").field("trans")->field("y")->as_num(), 2.0f);
  EXPECT_EQ(p.get("t").type(), "robtarget");
}

TEST(RapidData, VarRestartsAndPersKeepsItsValue) {
  Program p;
  ASSERT_TRUE(p.load(module(R"(
  VAR num runs_var := 0;
  PERS num runs_pers := 0;
  CONST num INCREMENT := 1;)",
                            R"(
    runs_var := runs_var + INCREMENT;
    runs_pers := runs_pers + INCREMENT;)")));
  p.run();
  p.run();
  EXPECT_EQ(p.num("runs_var"), 1.0f);
  EXPECT_EQ(p.num("runs_pers"), 2.0f);
}

TEST(RapidControl, ForTestAndCompactIf) {
  Program p;
  run_to_end(p, module(R"(
  VAR num up := 0; VAR num down := 0; VAR num stepped := 0; VAR num last := 0;
  VAR string word := "";
  VAR num flags := 0;
  VAR bool moving := TRUE;
  FUNC string Name(num n)
    TEST n
    CASE 1, 2:
      RETURN "small";
    CASE 3:
      RETURN "three";
    DEFAULT:
      RETURN "big";
    ENDTEST
  ENDFUNC)",
                       R"(
    FOR i FROM 1 TO 4 DO
      up := up + i;
    ENDFOR
    FOR i FROM 3 TO 1 DO
      down := down * 10 + i;
    ENDFOR
    FOR i FROM 0 TO 10 STEP 5 DO
      stepped := stepped + 1;
      last := i;
    ENDFOR
    word := Name(2) + "," + Name(3) + "," + Name(7);
    IF moving flags := flags + 1;
    IF NOT moving flags := flags + 2;)"));
  EXPECT_EQ(p.num("up"), 10.0f);
  EXPECT_EQ(p.num("down"), 321.0f);  // STEP -1 when FROM > TO
  EXPECT_EQ(p.num("stepped"), 3.0f);
  EXPECT_EQ(p.num("last"), 10.0f);
  EXPECT_EQ(p.string("word"), "small,three,big");
  EXPECT_EQ(p.num("flags"), 1.0f);
}

TEST(RapidControl, NotOpensTheWholeFirstLogicalTerm) {
  // <expr> ::= [NOT] <logical term> {OR <logical term>}: NOT a AND b is NOT (a AND b).
  Program p;
  run_to_end(p, module(R"(
  VAR bool a := TRUE; VAR bool b := FALSE;
  VAR bool r1; VAR bool r2; VAR bool r3;)",
                       R"(
    r1 := NOT a AND b;
    r2 := NOT b OR a;
    r3 := a AND (NOT b);)"));
  EXPECT_TRUE(p.boolean("r1"));
  EXPECT_TRUE(p.boolean("r2"));
  EXPECT_TRUE(p.boolean("r3"));
}

TEST(RapidParameters, OptionalSwitchAndConditionalArguments) {
  Program p;
  run_to_end(p, module(R"(
  VAR string log := "";
  VAR num caught := 0;
  PROC Note(string text, \num Count, \switch Loud)
    log := log + text;
    IF Present(Count) log := log + ValToStr(Count);
    IF Present(Loud) log := log + "!";
  ENDPROC
  PROC Forward(\num Count, \switch Loud)
    Note "f" \Count?Count \Loud?Loud;
  ENDPROC
  PROC UseAbsent(\num Count)
    log := log + ValToStr(Count);
  ERROR
    caught := ERRNO;
    TRYNEXT;
  ENDPROC)",
                       R"(
    Note "a";
    Note "b" \Count:=2;
    Note "c" \Loud;
    Forward \Count:=3 \Loud;
    Forward;
    UseAbsent;)"));
  EXPECT_EQ(p.string("log"), "ab2c!f3!f");
  EXPECT_EQ(p.num("caught"), errnum(ErrorCode::ERR_ARGNOTPER));
}

TEST(RapidNames, AreCaseInsensitive) {
  Program p;
  run_to_end(p,
             "module M\n  var NUM Counter := 1;\n  proc MAIN()\n    COUNTER := counter + 1;\n"
             "  endproc\nENDMODULE\n");
  EXPECT_EQ(p.num("counter"), 2.0f);
}

}  // namespace
}  // namespace contourd::cell::rapid
