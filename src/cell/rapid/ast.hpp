#pragma once
// The syntax tree of one RAPID module, as the parser builds it; the checker then fills in the
// fields marked "checked" (what every name refers to, every expression's type, how each argument
// maps to a parameter), and the interpreter executes the checked tree.
#include <memory>
#include <string>
#include <vector>

#include "contourd/cell/rapid/engine.hpp"
#include "lexer.hpp"

namespace contourd::cell::rapid {

struct Type;
struct RoutineDef;
struct Routine;
struct DataDecl;
struct ParamDecl;

/// A static type: a data type and 0 (a single value) to 3 array dimensions. `type == nullptr`
/// is an expression whose type is unknown after an error (no further diagnostics about it).
struct StaticType {
  const Type* type = nullptr;
  int dims = 0;
  bool literal = false;  ///< a numeric expression of literals only: typed num or dnum by context
};

enum class Op : std::uint8_t {
  plus,
  minus,
  times,
  divide,
  int_div,
  modulo,  // + - * / DIV MOD
  less,
  less_equal,
  equal,
  not_equal,
  greater_equal,
  greater,
  op_and,
  op_or,
  op_xor,
  op_not
};
const char* to_string(Op op);

enum class DataKind : std::uint8_t { constant, variable, persistent };

/// What a name in an expression refers to (checked).
struct Binding {
  enum class Kind : std::uint8_t {
    none,
    module_data,
    predefined,
    local,
    errno_var,
    intno_var
  } kind = Kind::none;
  int slot = -1;  ///< module data / predefined index, or the frame slot of a parameter, routine
                  ///< data or FOR variable
  const DataDecl* decl = nullptr;    ///< module or routine data
  const ParamDecl* param = nullptr;  ///< a parameter of the current routine
  bool for_variable = false;
};

struct Expr;
using ExprPtr = std::unique_ptr<Expr>;

/// One argument of a call: positional `expr`, optional `\Name`, `\Name:=expr` or conditional
/// `\Name?parameter`.
struct Argument {
  Pos pos;
  bool optional = false;    ///< written with a backslash
  std::string name;         ///< the optional argument's name as written
  ExprPtr value;            ///< null for a switch or a conditional argument
  std::string conditional;  ///< `\Name?param`: the current routine's optional parameter
  Pos conditional_pos;
  // checked
  int param = -1;  ///< index into the callee's parameters
  const ParamDecl* conditional_param = nullptr;
  int conditional_slot = -1;
};

struct Expr {
  enum class Kind : std::uint8_t {
    number,
    string,
    boolean,
    name,
    component,
    index,
    call,
    aggregate,
    unary,
    binary
  } kind = Kind::number;
  Pos pos;
  double number = 0.0;    ///< number: binary64 value
  float number_f = 0.0f;  ///< number: binary32 value
  bool boolean = false;
  std::string text;  ///< string value; name, component name or function name as written
  Op op = Op::plus;
  std::vector<ExprPtr> children;  ///< component/index: [0] the base, then the indices; unary:
                                  ///< [0]; binary: [0] [1]; aggregate: the elements
  std::vector<Argument> args;     ///< call
  bool placeholder = false;  ///< stands for an expression that did not parse (no type, no check)

  // checked
  StaticType type;
  Binding binding;                      ///< name
  int component = -1;                   ///< component: its index in the record
  const RoutineDef* builtin = nullptr;  ///< call of an engine or host function
  const Routine* function = nullptr;    ///< call of a FUNC of the module
  enum class Intrinsic : std::uint8_t { none, present, dim } intrinsic = Intrinsic::none;
};

struct Stmt;
using StmtPtr = std::unique_ptr<Stmt>;
using Block = std::vector<StmtPtr>;

struct TestCase {
  Pos pos;
  bool is_default = false;
  std::vector<ExprPtr> values;
  Block body;
};

struct Stmt {
  enum class Kind : std::uint8_t {
    assign,
    call,
    if_,
    while_,
    for_,
    test,
    return_,
    raise,
    retry,
    trynext,
    exit,
    connect
  } kind = Kind::assign;
  Pos pos;
  ExprPtr target;  ///< assign: the data written; connect: the intnum variable
  ExprPtr value;   ///< assign: the value; return: the value (or null); raise: the errno (or null);
                   ///< test: the tested value; while: the condition
  std::string name;  ///< call: the procedure; for: the loop variable; connect: the trap
  Pos name_pos;
  std::vector<Argument> args;
  std::vector<ExprPtr> conditions;  ///< if: IF and ELSEIF conditions
  std::vector<Block> blocks;        ///< if: one per condition, then ELSE; while/for: [0]
  ExprPtr from, to, step;           ///< for
  std::vector<TestCase> cases;      ///< test
  bool compact = false;             ///< the compact IF: IF cond statement;

  // checked
  const RoutineDef* builtin = nullptr;  ///< call of an engine or host instruction
  const Routine* procedure = nullptr;   ///< call of a PROC of the module; connect: the TRAP
  int slot = -1;                        ///< for: the loop variable's frame slot
};

struct DataDecl {
  Pos pos;
  DataKind kind = DataKind::variable;
  bool local = false;
  bool task = false;
  std::string type_name;
  Pos type_pos;
  std::string name;
  Pos name_pos;
  std::vector<ExprPtr> dims;  ///< {n1, n2, n3}
  ExprPtr init;

  // checked
  StaticType type;
  int slot = -1;                            ///< module data index, or frame slot
  std::vector<const DataDecl*> depends_on;  ///< module CONSTs the initialiser and dims use
  // evaluated at load
  std::vector<int> dim_sizes;
  Value initial;  ///< the value it starts with (its initialiser, or the type's default)
};

struct ParamDecl {
  Pos pos;
  ParamSpec::Mode mode = ParamSpec::Mode::in;
  bool optional = false;
  bool is_switch = false;
  int alternative_group = 0;
  std::string type_name;
  Pos type_pos;
  std::string name;
  Pos name_pos;
  int dims = 0;  ///< {*}, {*,*}, {*,*,*}

  // checked
  StaticType type;
  int slot = -1;
};

struct Routine {
  enum class Kind : std::uint8_t { proc, func, trap } kind = Kind::proc;
  Pos pos;
  bool local = false;
  std::string return_type_name;
  Pos return_type_pos;
  std::string name;
  Pos name_pos;
  std::vector<ParamDecl> params;
  std::vector<DataDecl> data;
  Block body;
  bool has_error_handler = false;
  Pos error_pos;
  std::vector<ExprPtr> error_filter;  ///< ERROR (n, ERR_X): only these errnos
  Block error_handler;
  bool has_undo_handler = false;
  Pos undo_pos;
  Block undo_handler;
  Pos end_pos;                     ///< ENDPROC / ENDFUNC / ENDTRAP
  bool has_syntax_errors = false;  ///< statements were dropped: no RETURN-path check

  // checked
  StaticType return_type;
  int frame_size = 0;
  std::vector<int> error_filter_values;  ///< evaluated at load
};

struct Module {
  std::string name;
  Pos pos;
  std::vector<std::string> attributes;
  std::vector<DataDecl> data;
  std::vector<std::unique_ptr<Routine>> routines;
};

}  // namespace contourd::cell::rapid
