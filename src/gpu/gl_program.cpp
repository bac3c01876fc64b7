#include "gpu/gl_program.h"

#include <regex>
#include <set>
#include <sstream>
#include <vector>

#include "core/timer.h"

namespace vfsd::gpu {

std::string quote_log_lines(const std::string& log, const std::string& body) {
  std::vector<std::string> lines;
  {
    std::istringstream is(body);
    std::string l;
    while (std::getline(is, l)) lines.push_back(l);
  }
  // Mesa: "0:12(3): error: ...";  NVIDIA: "0(12) : error C0000: ...";  others: "ERROR: 0:12: ...".
  static const std::regex pattern(R"((?:^|\s|:)0[:(](\d+)[):(])");
  std::set<int> named;
  for (std::sregex_iterator it(log.begin(), log.end(), pattern), end; it != end; ++it)
    named.insert(std::stoi((*it)[1].str()));
  std::ostringstream os;
  for (int n : named) {
    if (n < 1 || n > static_cast<int>(lines.size())) continue;
    os << "  " << n << " | " << lines[n - 1] << "\n";
  }
  return os.str();
}

GlProgram::GlProgram(const GlFunctions& gl, const std::string& name, const std::string& preamble,
                     const std::string& body)
    : gl_(gl) {
  Stopwatch watch;
  const std::string source = preamble + "#line 1\n" + body;
  const GLuint shader = gl_.CreateShader(GL_COMPUTE_SHADER);
  if (!shader) VFSD_THROW(BackendUnavailable, name, ": glCreateShader(GL_COMPUTE_SHADER) failed");
  const GLchar* src = source.c_str();
  const GLint len = static_cast<GLint>(source.size());
  gl_.ShaderSource(shader, 1, &src, &len);
  gl_.CompileShader(shader);
  auto shader_log = [&] {
    GLint n = 0;
    gl_.GetShaderiv(shader, GL_INFO_LOG_LENGTH, &n);
    std::string log(n > 0 ? n : 0, '\0');
    if (n > 0) gl_.GetShaderInfoLog(shader, n, nullptr, log.data());
    while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
    return log;
  };
  GLint ok = 0;
  gl_.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    const std::string log = shader_log();
    gl_.DeleteShader(shader);
    const std::string quoted = quote_log_lines(log, body);
    throw GlShaderError(
        vfsd::detail::concat(name, ": GLSL compile error:\n", log, quoted.empty() ? "" : "\nat:\n", quoted), log);
  }
  warnings_ = shader_log();
  program_ = gl_.CreateProgram();
  gl_.AttachShader(program_, shader);
  gl_.LinkProgram(program_);
  gl_.DeleteShader(shader);  // flagged; freed with the program
  gl_.GetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint n = 0;
    gl_.GetProgramiv(program_, GL_INFO_LOG_LENGTH, &n);
    std::string log(n > 0 ? n : 0, '\0');
    if (n > 0) gl_.GetProgramInfoLog(program_, n, nullptr, log.data());
    while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
    gl_.DeleteProgram(program_);
    program_ = 0;
    throw GlShaderError(vfsd::detail::concat(name, ": GLSL link error:\n", log), log);
  }
  build_ms_ = watch.elapsed_ms();
}

GlProgram::~GlProgram() {
  if (program_) gl_.DeleteProgram(program_);
}

}  // namespace vfsd::gpu
