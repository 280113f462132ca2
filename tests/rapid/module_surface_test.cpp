// The controller names each shipped module uses without declaring them (data types,
// instructions, functions, predefined data, optional argument names), from the RAPID engine's
// lexer and parser, against its documented list: rapid_builtins.txt for rapid/ContourServer.mod,
// rapid_egm_builtins.txt for rapid/ContourEGM.mod. Every listed name is used and every name used
// is listed. The world routines among them are exactly the ones the virtual cell must register
// (abb_world.hpp), each used by one module at least; the rest the engine provides.
#include <gtest/gtest.h>

#include <functional>
#include <set>
#include <sstream>
#include <string>

#include "abb_world.hpp"
#include "module_source.hpp"
#include "rapid/ast.hpp"
#include "rapid/lexer.hpp"
#include "rapid/parser.hpp"
#include "rapid_consistency.hpp"

namespace contourd::rapid_check {
namespace {

namespace r = contourd::cell::rapid;

/// A list file: one name per line, '#' starts a comment; names are case-insensitive.
std::set<std::string> listed_names(const std::string& file) {
  const std::string path = std::string(CONTOURD_SOURCE_DIR) + "/tests/rapid/" + file;
  std::istringstream in(read_file(path));
  std::set<std::string> names;
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    std::istringstream words(line.substr(0, line.find('#')));
    std::string name, extra;
    if (!(words >> name)) continue;
    if (words >> extra) ADD_FAILURE() << path << ":" << number << ": one name per line";
    if (!names.insert(lower(name)).second) {
      ADD_FAILURE() << path << ":" << number << ": " << name << " is listed twice";
    }
  }
  return names;
}

/// Every name the module declares: data, routines, parameters, routine data, FOR variables.
std::set<std::string> declared_names(const r::Module& m) {
  std::set<std::string> out;
  for (const r::DataDecl& d : m.data) out.insert(lower(d.name));
  std::function<void(const r::Block&)> walk = [&](const r::Block& b) {
    for (const r::StmtPtr& s : b) {
      if (s->kind == r::Stmt::Kind::for_) out.insert(lower(s->name));
      for (const r::Block& inner : s->blocks) walk(inner);
      for (const r::TestCase& c : s->cases) walk(c.body);
    }
  };
  for (const auto& routine : m.routines) {
    out.insert(lower(routine->name));
    for (const r::ParamDecl& p : routine->params) out.insert(lower(p.name));
    for (const r::DataDecl& d : routine->data) out.insert(lower(d.name));
    walk(routine->body);
    walk(routine->error_handler);
    walk(routine->undo_handler);
  }
  return out;
}

/// The identifiers the module uses that it does not declare, and the optional argument names
/// (after '\\'); record components (after '.') are the data types' own.
std::set<std::string> external_names(const std::string& module = "ContourServer.mod") {
  const std::string source = module == "ContourServer.mod"
                                 ? module_source()
                                 : read_file(std::string(CONTOURD_SOURCE_DIR) + "/rapid/" + module);
  const r::LexResult lex = r::tokenize(source, module);
  EXPECT_TRUE(lex.diagnostics.empty());
  const r::ParseResult parsed = r::parse(lex.tokens, module);
  EXPECT_TRUE(parsed.diagnostics.empty());
  const std::set<std::string> declared = declared_names(*parsed.module);
  std::set<std::string> out;
  for (std::size_t i = 0; i < lex.tokens.size(); ++i) {
    const r::Token& t = lex.tokens[i];
    if (t.kind != r::TokenKind::identifier || r::is_reserved_word(t.lower)) continue;
    if (i > 0 && lex.tokens[i - 1].kind == r::TokenKind::symbol && lex.tokens[i - 1].text == ".") {
      continue;
    }
    if (i > 0 && lex.tokens[i - 1].lower == "module") continue;
    const bool optional_argument =
        i > 0 && lex.tokens[i - 1].kind == r::TokenKind::symbol && lex.tokens[i - 1].text == "\\";
    if (optional_argument || declared.count(t.lower) == 0) out.insert(t.lower);
  }
  return out;
}

void expect_listed_exactly(const std::string& module, const std::string& list) {
  const std::set<std::string> used = external_names(module);
  const std::set<std::string> listed = listed_names(list);
  for (const std::string& n : used)
    EXPECT_TRUE(listed.count(n) != 0) << module << ": " << n << " is used, not listed in " << list;
  for (const std::string& n : listed)
    EXPECT_TRUE(used.count(n) != 0)
        << module << ": " << n << " is listed in " << list << ", not used";
}

TEST(RapidModuleSurface, EveryNameUsedIsListedAndEveryListedNameIsUsed) {
  expect_listed_exactly("ContourServer.mod", "rapid_builtins.txt");
}

TEST(RapidModuleSurface, EveryNameTheEgmModuleUsesIsListedAndEveryListedNameIsUsed) {
  expect_listed_exactly("ContourEGM.mod", "rapid_egm_builtins.txt");
}

TEST(RapidModuleSurface, TheWorldRoutinesAreListedAndUsed) {
  std::set<std::string> used = external_names("ContourServer.mod");
  used.merge(external_names("ContourEGM.mod"));
  for (const r::RoutineSpec& spec : rapid_world::world_specs()) {
    EXPECT_TRUE(used.count(lower(spec.name)) != 0) << spec.name << " is used by no module";
  }
}

}  // namespace
}  // namespace contourd::rapid_check
