#include "submission/stage.h"

#include "cg/error.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <sys/stat.h>
#include <unistd.h>

namespace cg::grader {

namespace fs = std::filesystem;

namespace {

// What a directory entry is, in words, for a note ("a symbolic link", "a FIFO").
const char* kindOf(mode_t mode) {
    if (S_ISLNK(mode)) return "a symbolic link";
    if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
    if (S_ISSOCK(mode)) return "a socket";
    if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
    if (S_ISDIR(mode)) return "a folder";
    return "not a regular file";
}

struct Read {
    std::string text;
    std::string refused;  // why it was not taken; "" when taken
    bool missing = false;
};

// Reads `rel` below the folder `rootFd`, one path component at a time, following no
// symbolic link and opening nothing that is not a folder or a regular file.
Read readBeneath(int rootFd, const std::string& rel, size_t maxBytes) {
    Read r;
    int dir = dup(rootFd);
    size_t at = 0;
    std::string shown;
    while (true) {
        const size_t slash = rel.find('/', at);
        const std::string part = rel.substr(at, slash == std::string::npos ? std::string::npos : slash - at);
        shown += (shown.empty() ? "" : "/") + part;
        const bool last = slash == std::string::npos;
        struct stat st {};
        if (fstatat(dir, part.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) {
            close(dir);
            r.missing = errno == ENOENT || errno == ENOTDIR;
            if (!r.missing) r.refused = shown + ": cannot be read (" + std::strerror(errno) + ")";
            return r;
        }
        if (!last && !S_ISDIR(st.st_mode)) {
            close(dir);
            r.refused = shown + " is " + kindOf(st.st_mode) + ", not a folder";
            return r;
        }
        if (last && !S_ISREG(st.st_mode)) {
            close(dir);
            r.refused = shown + " is " + kindOf(st.st_mode) + ", not a file";
            return r;
        }
        // O_NOFOLLOW and O_NONBLOCK: should the entry change between the look and the
        // open (a race), a link is still not followed and a FIFO still does not block.
        const int fd = openat(dir, part.c_str(),
                              (last ? O_RDONLY : O_RDONLY | O_DIRECTORY) | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
        close(dir);
        if (fd < 0) {
            r.refused = shown + ": cannot be opened (" + std::strerror(errno) + ")";
            return r;
        }
        struct stat opened {};
        fstat(fd, &opened);
        if (opened.st_ino != st.st_ino || opened.st_dev != st.st_dev ||
            (last ? !S_ISREG(opened.st_mode) : !S_ISDIR(opened.st_mode))) {
            close(fd);
            r.refused = shown + " changed while it was read";
            return r;
        }
        if (!last) {
            dir = fd;
            at = slash + 1;
            continue;
        }
        if (static_cast<size_t>(opened.st_size) > maxBytes) {
            close(fd);
            r.refused = shown + " is " + std::to_string(opened.st_size / 1024) + " KiB, over the limit of " +
                        std::to_string(maxBytes / 1024) + " KiB for one file";
            return r;
        }
        char buffer[65536];
        for (ssize_t n; (n = read(fd, buffer, sizeof buffer)) > 0;) {
            r.text.append(buffer, static_cast<size_t>(n));
            if (r.text.size() > maxBytes) break;
        }
        close(fd);
        if (r.text.size() > maxBytes) {
            r.refused = shown + " grew over the limit of " + std::to_string(maxBytes / 1024) + " KiB while it was read";
            r.text.clear();
        } else if (r.text.find('\0') != std::string::npos) {
            r.refused = shown + " holds NUL bytes: not a text source file (saved as UTF-16? save it as UTF-8)";
            r.text.clear();
        }
        return r;
    }
}

void writeFile(const fs::path& path, const std::string& text) {
    fs::create_directories(path.parent_path());
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!out) throw Error(path.string() + ": cannot write the staged copy");
    fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read |
                              fs::perms::others_read);
}

std::string readTrusted(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path.string() + ": cannot read (part of the grader's own tree)");
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace

StageReport stageSubmission(const std::string& submission, const std::string& stubs,
                            const std::string& contractInclude, const std::vector<std::string>& wanted,
                            const std::string& dest, const StageLimits& limits) {
    StageReport report;
    const int root = open(submission.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (root < 0) {
        report.notes.push_back("The submission folder " + submission + " cannot be opened (" + std::strerror(errno) +
                               "): everything is graded as the stubs.");
    }
    for (const std::string& rel : wanted) {
        Read r;
        if (root >= 0) {
            r = readBeneath(root, rel, limits.maxFileBytes);
        } else {
            r.missing = true;
        }
        if (r.refused.empty() && !r.missing && report.bytes + r.text.size() > limits.maxTotalBytes) {
            r.refused = rel + " would take the submission over its limit of " +
                        std::to_string(limits.maxTotalBytes / 1024) + " KiB in all";
            r.text.clear();
        }
        std::string how = "submitted";
        if (!r.refused.empty()) {
            how = "refused: " + r.refused + ": the stub";
            report.notes.push_back(r.refused + ": not taken; " + rel +
                                   " is graded as the stub. Submit the source file itself.");
            r.text = readTrusted(fs::path(stubs) / rel);
        } else if (r.missing) {
            how = "missing: the stub";
            r.text = readTrusted(fs::path(stubs) / rel);
        } else {
            report.bytes += r.text.size();
        }
        writeFile(fs::path(dest) / rel, r.text);
        report.files.emplace_back(rel, how);
    }
    if (root >= 0) close(root);
    // The contract's headers, copied: the compiler may read this copy, never the tree.
    for (const auto& entry : fs::directory_iterator(fs::path(contractInclude) / "cg")) {
        if (entry.is_regular_file()) {
            writeFile(fs::path(dest) / "include" / "cg" / entry.path().filename(), readTrusted(entry.path()));
        }
    }
    return report;
}

}  // namespace cg::grader
