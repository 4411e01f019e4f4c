// The journal of an ensemble's finished rows (ensemble_journal.hpp). Text, so that it can
// be read with a pager: a header of `key value` lines, then per member a line
//   row MEMBER FAILED ROW_BYTES EVENTS_BYTES
// followed by those bytes (its line of ensemble.csv and its lines of events.csv).
#include "ensemble_journal.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace tfem::runner {

namespace {

constexpr const char* magic = "tfem ensemble journal 1";

// The options on one line: a newline in an option's value would end the header line.
std::string one_line(const std::string& text) {
  std::string s;
  for (char c : text) s += c == '\n' ? std::string("\\n") : std::string(1, c);
  return s;
}

std::string header_text(const ensemble_identity& id) {
  return std::string(magic) + "\nmembers " + std::to_string(id.members) + "\nvalues " + id.values + "\nscheme " +
         one_line(id.scheme) + "\noptions " + one_line(id.options) + "\nrows\n";
}

void write_all(int fd, const std::string& data, const std::string& path) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error("writing " + path + " failed: " + std::strerror(errno));
    done += std::size_t(n);
  }
}

// What differs between the journal's header and this command, for the error message.
std::string difference(const std::string& key, const std::string& journal, const std::string& here) {
  if (key == "members") return "it has " + journal + " members, this command " + here;
  if (key == "values") return "the members' values differ (another --grid, or the --samples file changed)";
  if (key == "scheme")
    return "the scheme differs (another model file, --k, --quadrature or --iteration, or another build of tfem)";
  return "the options differ (journal: '" + journal + "'; this command: '" + here + "')";
}

}  // namespace

ensemble_journal::ensemble_journal(const std::string& path, const ensemble_identity& id) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot open " + path + " for writing: " + std::strerror(errno));
  write_all(fd_, header_text(id), path_);
}

ensemble_journal::ensemble_journal(const std::string& path, const ensemble_identity& id,
                                   std::vector<std::optional<member_row>>& rows)
    : path_(path) {
  const std::string what = path + ": --resume: ";
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw std::runtime_error(what + "cannot open (" + std::strerror(errno) +
                             "): nothing to resume (a run that completes removes its journal; ensemble.csv is "
                             "then its result)");
  std::stringstream whole;
  whole << in.rdbuf();
  const std::string text = whole.str();
  const std::string header = header_text(id);
  // The header line by line, so that the message can say which line differs.
  std::size_t at = 0, line_start = 0;
  std::istringstream expected(header);
  for (std::string want; std::getline(expected, want);) {
    const std::size_t end = text.find('\n', at);
    if (end == std::string::npos) throw std::runtime_error(what + "not a complete tfem ensemble journal (no header)");
    const std::string got = text.substr(at, end - at);
    line_start = at;
    at = end + 1;
    if (got == want) continue;
    if (line_start == 0) throw std::runtime_error(what + "not a tfem ensemble journal (its first line is '" + got + "')");
    const auto space = want.find(' ');
    const std::string key = want.substr(0, space);
    if (got.compare(0, key.size() + 1, key + " ") != 0)
      throw std::runtime_error(what + "not a tfem ensemble journal of this version (line '" + got + "')");
    throw std::runtime_error(what + "not the same ensemble: " +
                             difference(key, got.substr(key.size() + 1), want.substr(key.size() + 1)));
  }
  // The records; one cut short, or anything after it, is where the last writer died.
  std::size_t good = at;
  while (at < text.size()) {
    const std::size_t end = text.find('\n', at);
    if (end == std::string::npos) break;
    std::istringstream line(text.substr(at, end - at));
    std::string word;
    std::size_t member = 0, row_bytes = 0, events_bytes = 0;
    int failed = 0;
    if (!(line >> word >> member >> failed >> row_bytes >> events_bytes) || word != "row") break;
    const std::size_t body = end + 1;
    if (body + row_bytes + events_bytes > text.size()) break;
    if (member >= rows.size())
      throw std::runtime_error(path + ": member " + std::to_string(member + 1) + " of " + std::to_string(rows.size()) +
                               " members: the journal is damaged");
    member_row r;
    r.member = member;
    r.failed = failed != 0;
    r.row = text.substr(body, row_bytes);
    r.events = text.substr(body + row_bytes, events_bytes);
    rows[member] = std::move(r);
    at = good = body + row_bytes + events_bytes;
  }
  fd_ = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd_ < 0 || ::ftruncate(fd_, off_t(good)) != 0 || ::lseek(fd_, 0, SEEK_END) < 0)
    throw std::runtime_error("cannot open " + path + " for appending: " + std::strerror(errno));
}

ensemble_journal::~ensemble_journal() {
  if (fd_ >= 0) ::close(fd_);
}

void ensemble_journal::append(const member_row& row) {
  const std::string record = "row " + std::to_string(row.member) + " " + (row.failed ? "1" : "0") + " " +
                             std::to_string(row.row.size()) + " " + std::to_string(row.events.size()) + "\n" +
                             row.row + row.events;
  write_all(fd_, record, path_);
}

void ensemble_journal::remove() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  std::remove(path_.c_str());
}

}  // namespace tfem::runner
