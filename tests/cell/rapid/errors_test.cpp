// Error recovery: ERRNO, the ERROR handler of the failing routine, RETRY (bounded: then
// ERR_EXCRTYMAX to the caller), TRYNEXT, RETURN from a handler, RAISE to the caller's handler,
// ERROR (errno list) filters, an error nobody takes (the program stops where it is, with a
// controller-style event message), errors inside a handler, UNDO handlers when the program is
// stopped and when an error passes through a routine.
#include <gtest/gtest.h>

#include "rapid/errors.hpp"
#include "rapid_harness.hpp"

namespace contourd::cell::rapid {
namespace {

using testing::errnum;
using testing::module;
using testing::Program;
using testing::run_to_end;

TEST(RapidErrors, RetryReexecutesTheFailingInstruction) {
  Program p;
  run_to_end(p, module(R"(
  VAR num divisor := 0;
  VAR num result := 0;
  VAR num tries := 0;)",
                       R"(
    result := 10 / divisor;
  ERROR
    IF ERRNO = ERR_DIVZERO THEN
      tries := tries + 1;
      divisor := 2;
      RETRY;
    ENDIF)"));
  EXPECT_EQ(p.num("result"), 5.0f);
  EXPECT_EQ(p.num("tries"), 1.0f);
}

TEST(RapidErrors, RetryIsBoundedThenTheCallerGetsErrExcrtymax) {
  Program p;
  run_to_end(p, module(R"(
  VAR num tries := 0;
  VAR num caught := 0;
  VAR num zero := 0;
  PROC Divide()
    VAR num r;
    r := 1 / zero;
  ERROR
    tries := tries + 1;
    RETRY;
  ENDPROC)",
                       R"(
    Divide;
  ERROR
    caught := ERRNO;
    TRYNEXT;)"));
  EXPECT_EQ(p.num("tries"), 5.0f);  // the first failure and 4 retries
  EXPECT_EQ(p.num("caught"), errnum(ErrorCode::ERR_EXCRTYMAX));
}

TEST(RapidErrors, TrynextContinuesAfterTheFailingInstructionInsideABlock) {
  Program p;
  run_to_end(p, module(R"(
  VAR num a{3} := [1, 0, 4];
  VAR num sum := 0;
  VAR num skipped := 0;)",
                       R"(
    FOR i FROM 1 TO 3 DO
      sum := sum + 12 / a{i};
    ENDFOR
  ERROR
    skipped := skipped + 1;
    TRYNEXT;)"));
  EXPECT_EQ(p.num("sum"), 15.0f);  // 12 + 3: the division by zero is skipped, the loop goes on
  EXPECT_EQ(p.num("skipped"), 1.0f);
}

TEST(RapidErrors, RaisePropagatesToTheCallersHandlerAndReturnLeavesTheRoutine) {
  Program p;
  run_to_end(p, module(R"(
  VAR string trail := "";
  VAR num caught := 0;
  FUNC num Inner(num v)
    IF v < 0 RAISE 7;
    RETURN v;
  ERROR
    trail := trail + "inner ";
    RAISE;
  ENDFUNC
  FUNC num Middle(num v)
    trail := trail + "middle ";
    RETURN Inner(v) + 1;
  ENDFUNC
  FUNC num Outer(num v)
    RETURN Middle(v);
  ERROR
    caught := ERRNO;
    trail := trail + "outer";
    RETURN -100;
  ENDFUNC
  VAR num ok;
  VAR num failed;)",
                       R"(
    ok := Outer(5);
    failed := Outer(-5);)"));
  EXPECT_EQ(p.num("ok"), 6.0f);
  EXPECT_EQ(p.num("failed"), -100.0f);
  EXPECT_EQ(p.num("caught"), 7.0f);  // the program's own error number
  EXPECT_EQ(p.string("trail"), "middle middle inner outer");
}

TEST(RapidErrors, RaiseWithAnErrnoGoesToTheOwnHandlerFirst) {
  Program p;
  run_to_end(p, module(R"(
  VAR num seen := 0;
  VAR num illegal := 0;
  PROC Fail()
    RAISE 12;
  ERROR
    seen := ERRNO;
  ENDPROC
  PROC FailBadly()
    RAISE 200;
  ERROR
    illegal := ERRNO;
  ENDPROC)",
                       R"(
    Fail;
    FailBadly;)"));
  EXPECT_EQ(p.num("seen"), 12.0f);  // the end of the handler returns from the routine
  EXPECT_EQ(p.num("illegal"), errnum(ErrorCode::ERR_ILLRAISE));
}

TEST(RapidErrors, ErrorFilterTakesOnlyTheListedErrors) {
  Program p;
  run_to_end(p, module(R"(
  VAR num inner := 0;
  VAR num outer := 0;
  VAR num zero := 0;
  PROC Work(num which)
    VAR num r;
    VAR string s;
    IF which = 1 r := 1 / zero;
    IF which = 2 s := NumToStr(1, 2.5);
  ERROR (ERR_DIVZERO)
    inner := ERRNO;
    TRYNEXT;
  ENDPROC)",
                       R"(
    Work 1;
    Work 2;
  ERROR
    outer := ERRNO;
    TRYNEXT;)"));
  EXPECT_EQ(p.num("inner"), errnum(ErrorCode::ERR_DIVZERO));
  EXPECT_EQ(p.num("outer"), errnum(ErrorCode::ERR_NOTINTVAL));
}

TEST(RapidErrors, AnErrorNobodyTakesStopsTheProgramWithAnEventMessage) {
  Program p;
  ASSERT_TRUE(p.load(module(R"(
  VAR num after := 0;
  VAR string s40 := "1234567890123456789012345678901234567890";
  PROC Build()
    VAR string s;
    s := s40 + s40 + "!";
  ENDPROC)",
                            R"(
    Build;
    after := 1;)"),
                     "Errors.mod"));
  p.run();
  EXPECT_EQ(p.engine.phase(), Phase::stopped);
  const std::string expected =
      "40001 Execution error: routine Build, line 7 (Errors.mod:7:5): ERR_STRTOOLONG: string of "
      "81 characters, at most 80";
  EXPECT_EQ(p.engine.stop_message(), expected);
  ASSERT_EQ(p.host.lines.size(), 1u);
  EXPECT_EQ(p.host.lines[0], expected);
  EXPECT_EQ(p.num("after"), 0.0f);
}

TEST(RapidErrors, AnErrorInsideAHandlerIsNotRecoverable) {
  Program p;
  ASSERT_TRUE(p.load(module(R"(
  VAR num zero := 0;
  VAR num outer := 0;
  PROC Inner()
    VAR num r;
    r := 1 / zero;
  ERROR
    r := 1 DIV zero;
  ENDPROC)",
                            R"(
    Inner;
  ERROR
    outer := 1;
    TRYNEXT;)")));
  p.run();
  EXPECT_EQ(p.engine.phase(), Phase::stopped);
  EXPECT_NE(p.engine.stop_message().find("routine Inner, line 9"), std::string::npos)
      << p.engine.stop_message();
  EXPECT_NE(p.engine.stop_message().find("ERR_DIVZERO: DIV by zero"), std::string::npos);
  EXPECT_EQ(p.num("outer"), 0.0f);
}

TEST(RapidErrors, UndoRunsForEveryRoutineOnTheChainWhenStopped) {
  Program p;
  ASSERT_TRUE(p.load(module(R"(
  VAR string undone := "";
  PROC Inner()
    WaitTime 10;
  UNDO
    undone := undone + "inner ";
  ENDPROC
  PROC Middle()
    Inner;
  ENDPROC)",
                            R"(
    Middle;
  UNDO
    undone := undone + "main";)")));
  p.engine.start(p.host);
  ASSERT_EQ(p.engine.phase(), Phase::waiting);
  p.engine.stop();
  EXPECT_EQ(p.engine.phase(), Phase::stopped);
  EXPECT_EQ(p.string("undone"), "inner main");  // innermost first
  EXPECT_EQ(p.engine.stop_message(), "Program stopped by Engine::stop()");
}

TEST(RapidErrors, UndoRunsWhenAnErrorPassesThroughAndWhenStoppedAfterAnError) {
  Program p;
  ASSERT_TRUE(p.load(module(R"(
  VAR string undone := "";
  VAR num zero := 0;
  PROC Fails()
    VAR num r;
    r := 1 / zero;
  UNDO
    undone := undone + "fails ";
  ENDPROC
  PROC Unhandled()
    VAR num r;
    r := 2 / zero;
  UNDO
    undone := undone + "unhandled ";
  ENDPROC)",
                            R"(
    Fails;
    Unhandled;
  ERROR (ERR_NOTINTVAL)
    TRYNEXT;
  UNDO
    undone := undone + "main";)")));
  p.run();
  // Fails' error is not taken by main's filter: nobody takes it, the program stops inside Fails.
  EXPECT_EQ(p.engine.phase(), Phase::stopped);
  EXPECT_EQ(p.string("undone"), "");
  p.engine.stop();
  EXPECT_EQ(p.string("undone"), "fails main");

  // Now main takes ERR_DIVZERO: Fails is left by the error and its UNDO runs at once.
  Program q;
  ASSERT_TRUE(q.load(module(R"(
  VAR string undone := "";
  VAR num zero := 0;
  PROC Fails()
    VAR num r;
    r := 1 / zero;
  UNDO
    undone := undone + "fails ";
  ENDPROC)",
                            R"(
    Fails;
    undone := undone + "after ";
  ERROR
    TRYNEXT;
  UNDO
    undone := undone + "main";)")));
  q.run();
  EXPECT_EQ(q.string("undone"), "fails after ");
}

TEST(RapidErrors, ExitEndsTheProgram) {
  Program p;
  run_to_end(p, module("  VAR num n := 0;", "    n := 1;"));
  Program q;
  ASSERT_TRUE(q.load(module("  VAR num n := 0;", "    n := 1;\n    EXIT;\n    n := 2;")));
  q.run();
  EXPECT_EQ(q.num("n"), 1.0f);
  EXPECT_EQ(q.engine.stop_message(), "Program ended: EXIT in routine main, line 5 (t.mod:5:5)");
}

TEST(RapidErrors, RunawayRecursionStops) {
  Program p;
  ASSERT_TRUE(p.load(module(R"(
  FUNC num Deep(num n)
    RETURN Deep(n + 1);
  ENDFUNC
  VAR num r;)",
                            "    r := Deep(1);")));
  p.run();
  EXPECT_EQ(p.engine.phase(), Phase::stopped);
  EXPECT_NE(p.engine.stop_message().find("more than 200 nested calls"), std::string::npos)
      << p.engine.stop_message();
}

}  // namespace
}  // namespace contourd::cell::rapid
