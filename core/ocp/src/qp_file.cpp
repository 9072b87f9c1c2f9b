// Text reader and writer of OCP QPs and their solutions (docs/qp-file-format.md).

#include "furrow/ocp/qp_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <istream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace furrow::ocp {
namespace {

constexpr const char* kMagic = "furrow_ocp_qp";
constexpr int kVersion = 1;

std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

void write_matrix(std::ostream& out, const char* name, const Eigen::MatrixXd& m) {
  out << name << ' ' << m.rows() << ' ' << m.cols() << '\n';
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) out << (j > 0 ? " " : "  ") << number(m(i, j));
    out << '\n';
  }
}

void write_vector(std::ostream& out, const char* name, const Eigen::VectorXd& v) {
  out << name << ' ' << v.size() << '\n';
  if (v.size() == 0) return;
  for (Eigen::Index i = 0; i < v.size(); ++i) out << (i > 0 ? " " : "  ") << number(v[i]);
  out << '\n';
}

/// Whitespace-separated tokens with line numbers; '#' starts a comment to the end of the line.
class Tokens {
 public:
  explicit Tokens(std::istream& in) {
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.erase(hash);
      std::istringstream words(line);
      std::string word;
      while (words >> word) tokens_.push_back({word, number});
    }
  }

  bool done() const { return next_ >= tokens_.size(); }
  const std::string& peek() const {
    static const std::string kEnd = "<end of file>";
    return done() ? kEnd : tokens_[next_].text;
  }
  int line() const {
    return done() ? (tokens_.empty() ? 0 : tokens_.back().line) : tokens_[next_].line;
  }

  bool word(std::string& out) {
    if (done()) return fail("expected a word, found the end of the file");
    out = tokens_[next_++].text;
    return true;
  }
  bool expect(const std::string& keyword) {
    if (peek() != keyword) return fail("expected '" + keyword + "', found '" + peek() + "'");
    ++next_;
    return true;
  }
  bool integer(long& out) {
    const std::string& text = peek();
    char* end = nullptr;
    errno = 0;
    out = std::strtol(text.c_str(), &end, 10);
    if (done() || *end != '\0' || errno != 0 || end == text.c_str()) {
      return fail("expected an integer, found '" + text + "'");
    }
    ++next_;
    return true;
  }
  bool real(double& out) {
    const std::string& text = peek();
    char* end = nullptr;
    out = std::strtod(text.c_str(), &end);
    if (done() || *end != '\0' || end == text.c_str()) {
      return fail("expected a number, found '" + text + "'");
    }
    ++next_;
    return true;
  }
  bool fail(const std::string& why) {
    if (error_.empty()) error_ = "line " + std::to_string(line()) + ": " + why;
    return false;
  }
  const std::string& error() const { return error_; }

 private:
  struct Token {
    std::string text;
    int line;
  };
  std::vector<Token> tokens_;
  std::size_t next_ = 0;
  std::string error_;
};

bool read_sized(Tokens& t, const std::string& name, long rows, long cols, Eigen::MatrixXd& m) {
  long r = 0, c = 0;
  if (!t.expect(name) || !t.integer(r) || !t.integer(c)) return false;
  if (r != rows || c != cols) {
    return t.fail(name + " must be " + std::to_string(rows) + " x " + std::to_string(cols) +
                  ", the file says " + std::to_string(r) + " x " + std::to_string(c));
  }
  m.resize(rows, cols);
  for (long i = 0; i < rows; ++i)
    for (long j = 0; j < cols; ++j)
      if (!t.real(m(i, j))) return false;
  return true;
}

bool read_sized(Tokens& t, const std::string& name, long size, Eigen::VectorXd& v) {
  long n = 0;
  if (!t.expect(name) || !t.integer(n)) return false;
  if (n != size) {
    return t.fail(name + " must have " + std::to_string(size) + " entries, the file says " +
                  std::to_string(n));
  }
  v.resize(size);
  for (long i = 0; i < size; ++i)
    if (!t.real(v[i])) return false;
  return true;
}

bool read_stage_header(Tokens& t, int k) {
  long index = -1;
  if (!t.expect("stage") || !t.integer(index)) return false;
  if (index != k) return t.fail("expected stage " + std::to_string(k));
  return true;
}

/// The optional solution block of a document.
bool read_solution(Tokens& t, const OcpQpDimensions& d, QpFileContents& contents) {
  contents.solution.reset();
  if (t.peek() != "solution") return true;
  t.expect("solution");
  const long nx = d.nx, nu = d.nu;
  OcpQpSolution s(d);
  for (int k = 0; k <= d.horizon; ++k) {
    if (!read_stage_header(t, k) || !read_sized(t, "x", nx, s.x[k]) ||
        !read_sized(t, "lam_x_lower", nx, s.lam_x_lower[k]) ||
        !read_sized(t, "lam_x_upper", nx, s.lam_x_upper[k])) {
      return false;
    }
    if (k == d.horizon) break;
    if (!read_sized(t, "u", nu, s.u[k]) || !read_sized(t, "lam_u_lower", nu, s.lam_u_lower[k]) ||
        !read_sized(t, "lam_u_upper", nu, s.lam_u_upper[k]) || !read_sized(t, "pi", nx, s.pi[k])) {
      return false;
    }
  }
  if (!read_sized(t, "lam_initial", nx, s.lam_initial)) return false;
  contents.solution = std::move(s);
  return true;
}

/// One document, from the magic line to 'end'.
bool read_document(Tokens& t, QpFileContents& contents) {
  long version = 0, horizon = 0, nx = 0, nu = 0, fixed = 0;
  if (!t.expect(kMagic) || !t.integer(version)) return false;
  if (version != kVersion) {
    return t.fail("unsupported version " + std::to_string(version));
  }
  if (!t.expect("dimensions") || !t.integer(horizon) || !t.integer(nx) || !t.integer(nu)) {
    return false;
  }
  if (horizon < 1 || nx < 1 || nu < 0 || horizon > 1000000 || nx > 100000 || nu > 100000) {
    return t.fail("dimensions need horizon >= 1, nx >= 1, nu >= 0");
  }
  const OcpQpDimensions d{static_cast<int>(horizon), static_cast<int>(nx), static_cast<int>(nu)};
  OcpQp& qp = contents.qp;
  qp = OcpQp(d);
  if (!t.expect("initial_state_fixed") || !t.integer(fixed)) return false;
  if (fixed != 0 && fixed != 1) {
    return t.fail("initial_state_fixed must be 0 or 1");
  }
  qp.initial_state_fixed = fixed == 1;
  if (!read_sized(t, "initial_state", nx, qp.initial_state)) return false;
  for (int k = 0; k <= d.horizon; ++k) {
    if (!read_stage_header(t, k) || !read_sized(t, "Q", nx, nx, qp.Q[k]) ||
        !read_sized(t, "q", nx, qp.q[k]) || !read_sized(t, "x_lower", nx, qp.x_lower[k]) ||
        !read_sized(t, "x_upper", nx, qp.x_upper[k])) {
      return false;
    }
    if (k == d.horizon) break;
    if (!read_sized(t, "S", nu, nx, qp.S[k]) || !read_sized(t, "R", nu, nu, qp.R[k]) ||
        !read_sized(t, "r", nu, qp.r[k]) || !read_sized(t, "u_lower", nu, qp.u_lower[k]) ||
        !read_sized(t, "u_upper", nu, qp.u_upper[k]) || !read_sized(t, "A", nx, nx, qp.A[k]) ||
        !read_sized(t, "B", nx, nu, qp.B[k]) || !read_sized(t, "b", nx, qp.b[k])) {
      return false;
    }
  }
  if (!read_solution(t, d, contents)) return false;
  return t.expect("end");
}

}  // namespace

void write_qp(std::ostream& out, const OcpQp& qp, const OcpQpSolution* solution) {
  const auto& d = qp.dims;
  out << "# OCP QP: min sum 0.5 x'Qx + u'Sx + 0.5 u'Ru + q'x + r'u, x+ = A x + B u + b, boxes.\n";
  out << kMagic << ' ' << kVersion << '\n';
  out << "dimensions " << d.horizon << ' ' << d.nx << ' ' << d.nu << '\n';
  out << "initial_state_fixed " << (qp.initial_state_fixed ? 1 : 0) << '\n';
  write_vector(out, "initial_state", qp.initial_state);
  for (int k = 0; k <= d.horizon; ++k) {
    out << "stage " << k << '\n';
    write_matrix(out, "Q", qp.Q[k]);
    write_vector(out, "q", qp.q[k]);
    write_vector(out, "x_lower", qp.x_lower[k]);
    write_vector(out, "x_upper", qp.x_upper[k]);
    if (k == d.horizon) break;
    write_matrix(out, "S", qp.S[k]);
    write_matrix(out, "R", qp.R[k]);
    write_vector(out, "r", qp.r[k]);
    write_vector(out, "u_lower", qp.u_lower[k]);
    write_vector(out, "u_upper", qp.u_upper[k]);
    write_matrix(out, "A", qp.A[k]);
    write_matrix(out, "B", qp.B[k]);
    write_vector(out, "b", qp.b[k]);
  }
  if (solution != nullptr) {
    const OcpQpSolution& s = *solution;
    out << "solution\n";
    for (int k = 0; k <= d.horizon; ++k) {
      out << "stage " << k << '\n';
      write_vector(out, "x", s.x[k]);
      write_vector(out, "lam_x_lower", s.lam_x_lower[k]);
      write_vector(out, "lam_x_upper", s.lam_x_upper[k]);
      if (k == d.horizon) break;
      write_vector(out, "u", s.u[k]);
      write_vector(out, "lam_u_lower", s.lam_u_lower[k]);
      write_vector(out, "lam_u_upper", s.lam_u_upper[k]);
      write_vector(out, "pi", s.pi[k]);
    }
    write_vector(out, "lam_initial", s.lam_initial);
  }
  out << "end\n";
}

QpFileStatus read_qp(std::istream& in, QpFileContents& contents) {
  Tokens t(in);
  if (!read_document(t, contents)) return {false, t.error()};
  if (!t.done()) {
    t.fail("unexpected '" + t.peek() + "' after 'end'");
    return {false, t.error()};
  }
  return {};
}

QpFileStatus read_qp_sequence(std::istream& in, std::vector<QpFileContents>& sequence) {
  Tokens t(in);
  sequence.clear();
  while (!t.done()) {
    QpFileContents contents;
    if (!read_document(t, contents)) {
      return {false, "QP " + std::to_string(sequence.size() + 1) + ", " + t.error()};
    }
    sequence.push_back(std::move(contents));
  }
  return {};
}

QpFileStatus write_qp_file(const std::filesystem::path& path, const OcpQp& qp,
                           const OcpQpSolution* solution) {
  std::ofstream out(path);
  if (!out) return {false, "cannot open '" + path.string() + "' for writing"};
  write_qp(out, qp, solution);
  out.flush();
  if (!out) return {false, "writing '" + path.string() + "' failed"};
  return {};
}

QpFileStatus read_qp_sequence_file(const std::filesystem::path& path,
                                   std::vector<QpFileContents>& sequence) {
  std::ifstream in(path);
  if (!in) return {false, "cannot open '" + path.string() + "'"};
  QpFileStatus status = read_qp_sequence(in, sequence);
  if (!status.ok) status.message = path.string() + ": " + status.message;
  return status;
}

QpFileStatus read_qp_file(const std::filesystem::path& path, QpFileContents& contents) {
  std::ifstream in(path);
  if (!in) return {false, "cannot open '" + path.string() + "'"};
  QpFileStatus status = read_qp(in, contents);
  if (!status.ok) status.message = path.string() + ": " + status.message;
  return status;
}

}  // namespace furrow::ocp
