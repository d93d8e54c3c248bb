// The Acumen parser's entry points (the grammar is in parser_impl.h and parser2015.cpp).
#include "core/lang/parser.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/lang/lexer.h"
#include "core/lang/parser_impl.h"

namespace acumen {

using namespace parse_detail;

int binaryOpLevel(BinOp op) {
  for (const BinaryOpInfo& i : kBinaryOps) {
    if (i.op == op && i.tok != Tok::Colon) return i.level;
  }
  return prec::kPlusMinus;
}

// Lexical errors are found before syntax errors; show them all in source order. When the
// parser gave up ("too many errors; stopping here"), the lexer's errors beyond that point are
// dropped, so that the report really stops there.
static void sortFrom(Diagnostics& diags, size_t first) {
  auto& all = diags.all();
  auto begin = all.begin() + static_cast<std::ptrdiff_t>(first);
  std::stable_sort(begin, all.end(), [](const Diagnostic& a, const Diagnostic& b) {
    return a.range.begin < b.range.begin;
  });
  auto stop = std::find_if(begin, all.end(), [](const Diagnostic& d) {
    return d.kind == DiagKind::Other && d.message == kStopMessage;
  });
  if (stop == all.end()) return;
  Diagnostic last = *stop;
  all.erase(stop);
  begin = all.begin() + static_cast<std::ptrdiff_t>(first);
  all.erase(std::remove_if(begin, all.end(),
                           [&](const Diagnostic& d) { return d.range.begin > last.range.begin; }),
            all.end());
  all.push_back(std::move(last));
}

namespace {

// The dialect of a file (DIALECT-2015 1.5): skip comments and directives; the identifier `class`
// means 2013, `model` or the end of the file 2015. Anything else: the first `class` or `model`
// anywhere decides (the parser reports the stray token either way).
FileHeader scanHeader(const SourceFile& file) {
  // Streamed (lexEach): the header is usually decided by the first tokens, and the file may be
  // 16 MiB of them (check reads the header again while the parse tree is alive).
  FileHeader h;
  LexOptions lo;
  lo.dialect2015 = true;
  auto isClass = [&](const Token& t) {
    return t.kind == Tok::Ident && file.slice(t.range) == "class";
  };
  enum class At { Directives, DirectiveText, Anywhere } at = At::Directives;
  Directive d;
  lexEach(file.text(), lo, [&](const Token& t) {
    if (t.kind == Tok::Comment) return true;
    if (at == At::DirectiveText) {
      at = At::Directives;
      if (t.kind == Tok::StringLit) {
        std::string_view text = file.slice(t.range);
        text.remove_prefix(1);
        if (!(t.flags & TokUnterminated) && !text.empty()) text.remove_suffix(1);
        d.text = std::string(text);
        d.range.end = t.range.end;
        h.directives.push_back(std::move(d));
        return true;
      }
      h.directives.push_back(std::move(d));
    }
    if (at == At::Directives) {
      if (t.kind == Tok::HashSemantics || t.kind == Tok::HashInclude) {
        d = Directive{};
        d.kind = t.kind == Tok::HashSemantics ? Directive::Semantics : Directive::Include;
        d.range = t.range;
        at = At::DirectiveText;
        return true;
      }
      at = At::Anywhere;  // the first other token, then any: the first class or model decides
    }
    if (isClass(t)) h.dialect = Dialect::Acumen2013;
    return !isClass(t) && t.kind != Tok::KwModel;
  });
  if (at == At::DirectiveText) h.directives.push_back(std::move(d));
  return h;
}

// The models of an included file live in another SourceFile; every range they carry is moved
// to the #include line, so that a later error in them points there.
void anchorExpr(Expr& e, SourceRange r) {
  e.range = r;
  for (ExprPtr& a : e.args)
    if (a) anchorExpr(*a, r);
}

void anchorStmts(std::vector<StmtPtr>& ss, SourceRange r);

void anchorStmt(Stmt& s, SourceRange r) {
  s.range = r;
  for (SourceRange& nr : s.nameRanges) nr = r;
  for (ExprPtr& e : s.exprs)
    if (e) anchorExpr(*e, r);
  anchorStmts(s.body, r);
  anchorStmts(s.elseBody, r);
  for (SwitchCase& c : s.cases) {
    c.range = r;
    if (c.label) anchorExpr(*c.label, r);
    if (c.claim) anchorExpr(*c.claim, r);
    anchorStmts(c.body, r);
  }
}

void anchorStmts(std::vector<StmtPtr>& ss, SourceRange r) {
  for (StmtPtr& s : ss)
    if (s) anchorStmt(*s, r);
}

void anchorClass(ClassDecl& c, SourceRange r) {
  c.range = c.nameRange = r;
  for (Param& p : c.params) p.range = r;
  for (PrivateInit& pi : c.privates) {
    pi.range = pi.nameRange = r;
    if (pi.value) anchorExpr(*pi.value, r);
  }
  anchorStmts(c.body, r);
  c.synthesized = true;
}

std::string dirOf(const std::string& path) {
  size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

std::string baseName(const std::string& path) {
  size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

bool fileExists(const std::string& path) {
  SourceFile f;
  std::string err;
  return SourceFile::load(path, f, &err);
}

ParseResult parseFile(const SourceFile& file, Diagnostics& diags, const ParseOptions& opts,
                      std::vector<std::string>& stack);

// #include "F" (DIALECT-2015 1.4, FIX-17).
void followIncludes(const SourceFile& file, ParseResult& r, Diagnostics& diags,
                    const ParseOptions& opts, std::vector<std::string>& stack) {
  std::vector<ClassDecl> included;
  for (const Directive& d : r.program.directives) {
    if (d.kind != Directive::Include) continue;
    auto fail = [&](std::string msg) {
      diags.error(DiagKind::IncludeError, d.range, std::move(msg));
      ++r.errors;
    };
    std::string inLib = opts.stdlibDir.empty() ? std::string() : opts.stdlibDir + "/" + d.text;
    std::string beside = d.text.rfind('/', 0) == 0 ? d.text : dirOf(file.name()) + "/" + d.text;
    bool libHas = !inLib.empty() && fileExists(inLib);
    bool besideHas = fileExists(beside);
    if (libHas && besideHas && inLib != beside) {
      fail("\"" + d.text + "\" is defined in " + opts.stdlibDir + " and overwritten in " +
           dirOf(beside));
      continue;
    }
    if (!libHas && !besideHas) {
      fail("cannot open the included file \"" + d.text + "\" (looked " +
           (inLib.empty() ? std::string() : "in the folder " + opts.stdlibDir + " and ") +
           "beside this file)");
      continue;
    }
    std::string path = libHas ? inLib : beside;
    SourceFile inc;
    std::string err;
    if (!SourceFile::load(path, inc, &err)) {
      fail("cannot read the included file \"" + d.text + "\": " + err);
      continue;
    }
    std::string key = path;
    if (char* real = realpath(path.c_str(), nullptr)) {
      key = real;
      free(real);
    }
    if (std::find(stack.begin(), stack.end(), key) != stack.end()) {
      std::string chain;
      for (size_t i = std::find(stack.begin(), stack.end(), key) - stack.begin(); i < stack.size();
           ++i)
        chain += baseName(stack[i]) + " -> ";
      fail("#include cycle: " + chain + baseName(key));
      continue;
    }
    stack.push_back(key);
    Diagnostics local;
    ParseResult sub = parseFile(inc, local, opts, stack);
    stack.pop_back();
    size_t shown = 0;
    for (const Diagnostic& ld : local.all()) {
      if (ld.severity != Severity::Error) continue;
      if (++shown > 10) break;
      LineCol lc = inc.lineCol(ld.range.begin);
      fail("in the included file " + d.text + ":" + std::to_string(lc.line) + ":" +
           std::to_string(lc.column) + ": " + ld.message);
    }
    for (ClassDecl& c : sub.program.classes) {
      if (c.name == "Parameters" && c.synthesized && c.body.empty() && c.privates.empty())
        continue;  // appended again below
      anchorClass(c, d.range);
      included.push_back(std::move(c));
    }
  }
  if (included.empty()) return;
  for (ClassDecl& c : r.program.classes) included.push_back(std::move(c));
  r.program.classes = std::move(included);
}

ParseResult parseFile(const SourceFile& file, Diagnostics& diags, const ParseOptions& opts,
                      std::vector<std::string>& stack) {
  ParseResult r;
  size_t first = diags.all().size();
  const Dialect dialect = scanHeader(file).dialect;
  r.program.dialect = dialect;
  Parser p(file, diags, opts, dialect);
  if (dialect == Dialect::Acumen2015) {
    p.parseProgram2015(r.program);
  } else {
    p.parseProgram(r.program);
  }
  sortFrom(diags, first);
  r.errors = p.errors();
  r.warnings = p.warnings();
  // An unknown `#semantics` name is reported by the pipeline, and only when the directive
  // chooses the semantics (FIX-19: an explicit choice overrides it; chooseSemantics).
  if (opts.followIncludes) followIncludes(file, r, diags, opts, stack);
  if (dialect == Dialect::Acumen2015 && !r.program.classes.empty()) {
    // HEAD appends `model Parameters() =` to every file it reads (1.4).
    bool taken = false;
    for (const ClassDecl& c : r.program.classes) taken = taken || c.name == "Parameters";
    if (!taken) {
      ClassDecl params;
      params.name = "Parameters";
      params.synthesized = true;
      r.program.classes.push_back(std::move(params));
    }
  }
  return r;
}

struct SemanticsName {
  std::string_view name;
  std::string_view id;  // "" : not available here
};

// DIALECT-2015 1.4, "Semantics selection".
constexpr SemanticsName kSemanticsNames[] = {
    {"2015 Reference", "reference-2015"},
    {"reference2015", "reference-2015"},
    {"reference", "reference-2015"},
    {"2015 Optimized", "reference-2015"},
    {"optimized2015", "reference-2015"},
    {"optimized", "reference-2015"},
    {"2014 Reference", "reference-2014"},
    {"reference2014", "reference-2014"},
    {"2014 Optimized", "reference-2014"},
    {"optimized2014", "reference-2014"},
    {"2013 Reference", "traditional"},
    {"reference2013", "traditional"},
    {"2013 Optimized", "traditional"},
    {"optimized2013", "traditional"},
    {"2012 Reference", "sequential-2012"},
    {"reference2012", "sequential-2012"},
    {"2012 Optimized", "sequential-2012"},
    {"optimized2012", "sequential-2012"},
    {"imperative2012", "sequential-2012"},
    {"2012 Parallel", "sequential-2012"},
    {"parallel2012", "sequential-2012"},
    {"2013 PWL", ""},
    {"2013 EVT", ""},
    {"enclosure-pwl", ""},
    {"enclosure-evt", ""},
    {"2015 Enclosure", ""},
    {"enclosure2015", ""},
    {"enclosure2014", ""},
};

}  // namespace

ParseResult parseProgram(const SourceFile& file, Diagnostics& diags, const ParseOptions& opts) {
  std::vector<std::string> stack;
  std::string key = file.name();
  if (char* real = realpath(file.name().c_str(), nullptr)) {
    key = real;
    free(real);
  }
  stack.push_back(key);
  return parseFile(file, diags, opts, stack);
}

FileHeader readFileHeader(const SourceFile& file) {
  return scanHeader(file);
}

std::string semanticsIdForDirective(std::string_view s, std::string* error) {
  const SemanticsName* best = nullptr;
  for (const SemanticsName& n : kSemanticsNames) {
    if (s.substr(0, n.name.size()) != n.name) continue;
    // Anything after the name must be "-arg-arg..." (SemanticsImpl.apply).
    if (s.size() > n.name.size() && s[n.name.size()] != '-') continue;
    if (!best || n.name.size() > best->name.size()) best = &n;
  }
  // The empty name (HEAD's default, "2015 Optimized").
  if (!best && (s.empty() || s[0] == '-')) return "reference-2015";
  if (!best) {
    if (error) *error = "Unrecognized semantics string: " + std::string(s);
    return "";
  }
  if (best->id.empty()) {
    if (error)
      *error = "semantics \"" + std::string(s) +
               "\" not available (the enclosure "
               "semantics are not part of this tool)";
    return "";
  }
  return std::string(best->id);
}

std::string defaultSemanticsId(const FileHeader& header, std::string* error,
                               const Directive** directive) {
  for (const Directive& d : header.directives) {
    if (d.kind != Directive::Semantics) continue;
    if (directive) *directive = &d;
    return semanticsIdForDirective(d.text, error);
  }
  return header.dialect == Dialect::Acumen2015 ? "reference-2015" : "traditional";
}

ExprPtr parseExpression(const SourceFile& file, Diagnostics& diags, const ParseOptions& opts) {
  size_t first = diags.all().size();
  Parser p(file, diags, opts);
  ExprPtr e = p.parseWholeExpression();
  sortFrom(diags, first);
  return e;
}

}  // namespace acumen
