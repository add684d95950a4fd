// faultfs_probe WAY PATH [BYTES|TO]: one file operation the way a program under test makes it,
// printed as `WAY: RESULT ERRNO-NAME` for TestFaultFs. WAY: write (one write(2) of BYTES),
// writev (two halves), fwrite (one fwrite of BYTES, then fflush and fclose), ofstream (BYTES in
// 1000-byte pieces, then close), open (O_WRONLY|O_CREAT), read (O_RDONLY), mkdir, rename
// (PATH to TO), unlink.
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/uio.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace {

const char* errName(int e) {
    switch (e) {
    case 0: return "ok";
    case ENOSPC: return "ENOSPC";
    case EROFS: return "EROFS";
    case EEXIST: return "EEXIST";
    case ENOENT: return "ENOENT";
    default: return std::strerror(e);
    }
}

int report(const char* way, long long result, int err) {
    std::printf("%s: %lld %s\n", way, result, errName(err));
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: faultfs_probe WAY PATH [BYTES|TO]\n");
        return 2;
    }
    const std::string way = argv[1];
    const char* path = argv[2];
    const long long bytes = argc > 3 ? std::atoll(argv[3]) : 0;
    const std::vector<char> data(static_cast<size_t>(bytes > 0 ? bytes : 1), 'x');
    errno = 0;
    if (way == "write" || way == "writev") {
        const int fd = ::open(path, O_WRONLY | O_CREAT | O_APPEND, 0644);
        if (fd < 0)
            return report("open", -1, errno);
        ssize_t n;
        if (way == "write") {
            n = ::write(fd, data.data(), static_cast<size_t>(bytes));
        } else {
            const size_t half = static_cast<size_t>(bytes) / 2;
            iovec iov[2] = {{const_cast<char*>(data.data()), half},
                            {const_cast<char*>(data.data()) + half,
                             static_cast<size_t>(bytes) - half}};
            n = ::writev(fd, iov, 2);
        }
        const int e = n < 0 ? errno : 0;
        report(way.c_str(), n, e);
        errno = 0;
        const ssize_t again = ::write(fd, data.data(), 1);
        report("again", again, again < 0 ? errno : 0);
        ::close(fd);
        return 0;
    }
    if (way == "fwrite") {
        std::FILE* f = std::fopen(path, "wb");
        if (!f)
            return report("fopen", -1, errno);
        const size_t n = std::fwrite(data.data(), 1, static_cast<size_t>(bytes), f);
        const int e = n < static_cast<size_t>(bytes) ? errno : 0;
        report("fwrite", static_cast<long long>(n), e);
        const int flushed = std::fflush(f);
        report("ferror", std::ferror(f) != 0, 0);
        std::fclose(f);
        return flushed == 0 ? 0 : 0;
    }
    if (way == "ofstream") {
        std::ofstream os(path, std::ios::binary | std::ios::trunc);
        if (!os)
            return report("ofstream-open", -1, errno);
        for (long long done = 0; done < bytes; done += 1000)
            os.write(data.data(), static_cast<std::streamsize>(std::min(1000LL, bytes - done)));
        os.close();
        return report("ofstream", os.fail() ? -1 : 0, 0);
    }
    if (way == "open" || way == "read") {
        const int fd = ::open(path, way == "open" ? O_WRONLY | O_CREAT : O_RDONLY, 0644);
        report(way.c_str(), fd < 0 ? -1 : 0, fd < 0 ? errno : 0);
        if (fd >= 0)
            ::close(fd);
        return 0;
    }
    int r = -1;
    if (way == "mkdir")
        r = ::mkdir(path, 0755);
    else if (way == "rename" && argc > 3)
        r = std::rename(path, argv[3]);
    else if (way == "unlink")
        r = ::unlink(path);
    else {
        std::fprintf(stderr, "faultfs_probe: unknown way '%s'\n", way.c_str());
        return 2;
    }
    return report(way.c_str(), r, r < 0 ? errno : 0);
}
