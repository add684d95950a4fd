/// @file FaultFs.cc  An LD_PRELOAD shim that makes one folder behave like a small or a read-only
/// file system, for the full-disk and read-only tests where no mount namespace can be made
/// (a chroot, a container, a CI runner). No privilege needed.
///
/// Environment (read once, at the first intercepted call):
///   SPH_FAULTFS_ROOT   the folder (an absolute path); nothing outside it is touched
///   SPH_FAULTFS_PAGES  a limit of 4 KiB pages for all regular files under it together, as a
///                      tmpfs of that size counts them: a write that would take more stores what
///                      fits and returns the short count, the next one fails with ENOSPC
///   SPH_FAULTFS_RO=1   the folder is read-only: every open for writing or creating, mkdir,
///                      rename, link, unlink, truncate in it fails with EROFS
///
/// What it intercepts is what a process writes through: the open family (open, openat, creat,
/// fopen, their 64-bit and fortified names), write, writev, pwrite, fwrite (stdio's own writes
/// call glibc-internal symbols, so its streams under the folder are made unbuffered and fwrite
/// checks the room before it writes), ftruncate/fallocate, and the folder operations.
/// libstdc++'s filebuf (OpenVDB, our ofstreams) writes through write/writev; ffmpeg through write.
/// Only libc is used here: the shim is loaded into every program the command starts.

#ifndef _GNU_SOURCE
#define _GNU_SOURCE
#endif

#include <dirent.h>
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

namespace {

constexpr long kPage = 4096;

struct Config {
    bool loaded = false;
    bool active = false;
    bool readOnly = false;
    long long pages = -1; // -1: no limit
    char root[PATH_MAX] = {};
    size_t rootLen = 0;
};

extern "C" char** environ;

Config gConfig;
const Config kInactive;
int gState = 0; // 0: not read, 1: being read, 2: read (gConfig final)
// One write at a time under the folder: the room is measured and used in one step.
pthread_mutex_t gWriteLock = PTHREAD_MUTEX_INITIALIZER;

/// The next definition of @a name (libc's, or a sanitizer's interceptor), looked up once into
/// @a slot. No function-local static with a dynamic initialiser anywhere here: a sanitizer
/// runtime calls mkdir while it starts (log_path), before it can serve the guard functions
/// such a static needs (seen: TSan crashed in __cxa_guard_release and hung in its report).
template <typename F> F real(F& slot, const char* name) {
    F f = __atomic_load_n(&slot, __ATOMIC_RELAXED);
    if (!f) {
        f = reinterpret_cast<F>(dlsym(RTLD_NEXT, name));
        __atomic_store_n(&slot, f, __ATOMIC_RELAXED);
    }
    return f;
}

#define SPH_NEXT(type, name)                                                                      \
    using Next_ = type;                                                                           \
    static Next_ slot_ = nullptr; /* constant-initialised: no guard */                          \
    const Next_ next = real<Next_>(slot_, name)

void normalise(char* p);

// Only getenv and string functions here: this may run inside a call a sanitizer runtime makes
// while it starts, when its interceptors of realpath and the like may not work yet. The folder
// is given as a physical path (in_small_tmpfs.sh uses `pwd -P`).
void loadConfig() {
    const char* root = getenv("SPH_FAULTFS_ROOT");
    if (!root || root[0] != '/' || strlen(root) >= sizeof gConfig.root)
        return;
    strncpy(gConfig.root, root, sizeof gConfig.root - 1);
    normalise(gConfig.root);
    gConfig.rootLen = strlen(gConfig.root);
    while (gConfig.rootLen > 1 && gConfig.root[gConfig.rootLen - 1] == '/')
        gConfig.root[--gConfig.rootLen] = '\0';
    const char* ro = getenv("SPH_FAULTFS_RO");
    gConfig.readOnly = ro && strcmp(ro, "1") == 0;
    if (const char* pages = getenv("SPH_FAULTFS_PAGES"))
        gConfig.pages = atoll(pages);
    gConfig.active = gConfig.readOnly || gConfig.pages >= 0;
}

/// The settings, read from the environment at the first call that can see it, without locks
/// or realpath: a sanitizer runtime calls mkdir while it starts (for log_path), before its own
/// interceptors work (with realpath there, ASan's log_path left the shim off for the whole run).
/// A call before `environ` exists passes through unchecked.
const Config& config() {
    if (__atomic_load_n(&gState, __ATOMIC_ACQUIRE) == 2)
        return gConfig;
    if (!environ)
        return kInactive;
    int expected = 0;
    if (__atomic_compare_exchange_n(&gState, &expected, 1, false, __ATOMIC_ACQ_REL,
                                    __ATOMIC_ACQUIRE)) {
        loadConfig();
        __atomic_store_n(&gState, 2, __ATOMIC_RELEASE);
    }
    while (__atomic_load_n(&gState, __ATOMIC_ACQUIRE) != 2) {
        // Another thread is reading the environment: a few string operations.
    }
    return gConfig;
}

/// A constructor too, so that the settings are read before main in the usual case.
__attribute__((constructor)) void readSettingsEarly() {
    (void)config();
}

bool underRoot(const char* resolved) {
    const Config& c = config();
    return strncmp(resolved, c.root, c.rootLen) == 0 &&
           (resolved[c.rootLen] == '\0' || resolved[c.rootLen] == '/');
}

/// Removes "." and ".." and doubled slashes from the absolute path @a p, in place.
void normalise(char* p) {
    char out[PATH_MAX];
    size_t n = 0;
    const char* s = p;
    while (*s) {
        while (*s == '/')
            ++s;
        if (!*s)
            break;
        const char* e = s;
        while (*e && *e != '/')
            ++e;
        const size_t len = static_cast<size_t>(e - s);
        if (len == 1 && s[0] == '.') {
        } else if (len == 2 && s[0] == '.' && s[1] == '.') {
            while (n > 0 && out[n - 1] != '/')
                --n;
            if (n > 0)
                --n;
        } else if (n + 1 + len < sizeof out) {
            out[n++] = '/';
            memcpy(out + n, s, len);
            n += len;
        }
        s = e;
    }
    if (n == 0)
        out[n++] = '/';
    out[n] = '\0';
    memcpy(p, out, n + 1);
}

/// Whether @a path (relative to @a dirfd) names something under the folder: the parent is
/// resolved through symbolic links when it exists, the path is taken as written otherwise.
bool pathUnderRoot(int dirfd, const char* path) {
    if (!config().active || !path)
        return false;
    char full[PATH_MAX];
    if (path[0] == '/') {
        snprintf(full, sizeof full, "%s", path);
    } else {
        char base[PATH_MAX];
        if (dirfd == AT_FDCWD) {
            if (!getcwd(base, sizeof base))
                return false;
        } else {
            char link[64];
            snprintf(link, sizeof link, "/proc/self/fd/%d", dirfd);
            const ssize_t n = readlink(link, base, sizeof base - 1);
            if (n <= 0)
                return false;
            base[n] = '\0';
        }
        snprintf(full, sizeof full, "%s/%s", base, path);
    }
    normalise(full);
    if (underRoot(full))
        return true;
    // The parent through its symbolic links (a scratch folder under a linked /tmp, say).
    char* slash = strrchr(full, '/');
    if (!slash || slash == full)
        return false;
    *slash = '\0';
    char parent[PATH_MAX];
    if (!realpath(full, parent))
        return false;
    char joined[PATH_MAX];
    snprintf(joined, sizeof joined, "%s/%s", parent, slash + 1);
    return underRoot(joined);
}

bool fdUnderRoot(int fd) {
    if (!config().active || fd < 0)
        return false;
    char link[64], target[PATH_MAX];
    snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
    const ssize_t n = readlink(link, target, sizeof target - 1);
    if (n <= 0 || target[0] != '/')
        return false;
    target[n] = '\0';
    return underRoot(target);
}

/// The pages the regular files under @a dir take, leaving out the file @a skipDev/@a skipIno.
long long pagesUnder(const char* dir, dev_t skipDev, ino_t skipIno) {
    long long pages = 0;
    DIR* d = opendir(dir);
    if (!d)
        return 0;
    while (const dirent* e = readdir(d)) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        char p[PATH_MAX];
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        struct stat st;
        if (lstat(p, &st) != 0)
            continue;
        if (S_ISDIR(st.st_mode))
            pages += pagesUnder(p, skipDev, skipIno);
        else if (S_ISREG(st.st_mode) && !(st.st_dev == skipDev && st.st_ino == skipIno))
            pages += (st.st_size + kPage - 1) / kPage;
    }
    closedir(d);
    return pages;
}

/// The bytes of @a fd's file that may end at or before this offset (the room left), or -1
/// when there is no limit.
long long roomEnd(int fd) {
    const Config& c = config();
    if (c.pages < 0)
        return -1;
    struct stat st;
    if (fstat(fd, &st) != 0)
        return -1;
    const long long others = pagesUnder(c.root, st.st_dev, st.st_ino);
    const long long free = c.pages - others;
    return free > 0 ? free * kPage : 0;
}

bool writesFor(int flags) {
    return (flags & (O_WRONLY | O_RDWR | O_CREAT | O_TRUNC | O_APPEND)) != 0;
}

bool modeWrites(const char* mode) {
    return mode && (strchr(mode, 'w') || strchr(mode, 'a') || strchr(mode, '+'));
}

bool exists(int dirfd, const char* path) {
    struct stat st;
    return fstatat(dirfd, path, &st, 0) == 0;
}

/// EROFS for an open that would write in a read-only folder (a real read-only mount lets
/// O_CREAT open an existing file for reading).
bool refuseOpen(int dirfd, const char* path, int flags) {
    if (!config().readOnly || !writesFor(flags) || !pathUnderRoot(dirfd, path))
        return false;
    if ((flags & (O_WRONLY | O_RDWR | O_TRUNC | O_APPEND)) == 0 && exists(dirfd, path))
        return false;
    errno = EROFS;
    return true;
}

bool refuseChange(int dirfd, const char* path) {
    if (!config().readOnly || !pathUnderRoot(dirfd, path))
        return false;
    errno = EROFS;
    return true;
}

/// A write of @a n bytes at @a offset of @a fd under the limit: the bytes allowed (n, fewer,
/// or 0 with errno ENOSPC, then the caller returns -1).
size_t allowed(int fd, off_t offset, size_t n) {
    const long long end = roomEnd(fd);
    if (end < 0 || static_cast<long long>(offset) + static_cast<long long>(n) <= end)
        return n;
    if (end > offset)
        return static_cast<size_t>(end - offset);
    errno = ENOSPC;
    return 0;
}

off_t writeOffset(int fd) {
    const int fl = fcntl(fd, F_GETFL);
    if (fl >= 0 && (fl & O_APPEND)) {
        struct stat st;
        return fstat(fd, &st) == 0 ? st.st_size : 0;
    }
    const off_t off = lseek(fd, 0, SEEK_CUR);
    return off < 0 ? 0 : off;
}

struct Lock {
    Lock() { pthread_mutex_lock(&gWriteLock); }
    ~Lock() { pthread_mutex_unlock(&gWriteLock); }
};

int openMode(int flags, va_list ap) {
    return (flags & O_CREAT) || (flags & O_TMPFILE) == O_TMPFILE ? va_arg(ap, int) : 0;
}

} // namespace

extern "C" {

// --- opening ---------------------------------------------------------------------------------

#define SPH_FAULTFS_OPEN(name)                                                                    \
    int name(const char* path, int flags, ...) {                                                  \
        va_list ap;                                                                               \
        va_start(ap, flags);                                                                      \
        const int mode = openMode(flags, ap);                                                     \
        va_end(ap);                                                                               \
        if (refuseOpen(AT_FDCWD, path, flags))                                                    \
            return -1;                                                                            \
        SPH_NEXT(int (*)(const char*, int, ...), #name);                     \
        return next(path, flags, mode);                                                           \
    }
SPH_FAULTFS_OPEN(open)
SPH_FAULTFS_OPEN(open64)

#define SPH_FAULTFS_OPENAT(name)                                                                  \
    int name(int dirfd, const char* path, int flags, ...) {                                       \
        va_list ap;                                                                               \
        va_start(ap, flags);                                                                      \
        const int mode = openMode(flags, ap);                                                     \
        va_end(ap);                                                                               \
        if (refuseOpen(dirfd, path, flags))                                                       \
            return -1;                                                                            \
        SPH_NEXT(int (*)(int, const char*, int, ...), #name);                \
        return next(dirfd, path, flags, mode);                                                    \
    }
SPH_FAULTFS_OPENAT(openat)
SPH_FAULTFS_OPENAT(openat64)

// _FORTIFY_SOURCE's checked open(path, flags) without a mode.
#define SPH_FAULTFS_OPEN2(name)                                                                   \
    int name(const char* path, int flags) {                                                       \
        if (refuseOpen(AT_FDCWD, path, flags))                                                    \
            return -1;                                                                            \
        SPH_NEXT(int (*)(const char*, int), #name);                          \
        return next(path, flags);                                                                 \
    }
SPH_FAULTFS_OPEN2(__open_2)
SPH_FAULTFS_OPEN2(__open64_2)

int creat(const char* path, mode_t mode) {
    return open(path, O_WRONLY | O_CREAT | O_TRUNC, mode);
}
int creat64(const char* path, mode_t mode) {
    return open64(path, O_WRONLY | O_CREAT | O_TRUNC, mode);
}

#define SPH_FAULTFS_FOPEN(name)                                                                   \
    FILE* name(const char* path, const char* mode) {                                              \
        if (modeWrites(mode) && refuseOpen(AT_FDCWD, path, O_WRONLY | O_CREAT))                   \
            return nullptr;                                                                       \
        SPH_NEXT(FILE* (*)(const char*, const char*), #name);                \
        FILE* f = next(path, mode);                                                               \
        /* Unbuffered: every fwrite reaches the file at once, after the room check. */           \
        if (f && modeWrites(mode) && config().pages >= 0 && fdUnderRoot(fileno(f)))               \
            setvbuf(f, nullptr, _IONBF, 0);                                                       \
        return f;                                                                                 \
    }
SPH_FAULTFS_FOPEN(fopen)
SPH_FAULTFS_FOPEN(fopen64)

// --- writing ---------------------------------------------------------------------------------

ssize_t write(int fd, const void* buf, size_t n) {
    SPH_NEXT(ssize_t (*)(int, const void*, size_t), "write");
    if (!fdUnderRoot(fd) || config().pages < 0)
        return next(fd, buf, n);
    Lock lock;
    const size_t ok = allowed(fd, writeOffset(fd), n);
    if (ok == 0 && n > 0)
        return -1;
    return next(fd, buf, ok);
}

ssize_t writev(int fd, const struct iovec* iov, int count) {
    SPH_NEXT(ssize_t (*)(int, const struct iovec*, int), "writev");
    if (!fdUnderRoot(fd) || config().pages < 0)
        return next(fd, iov, count);
    Lock lock;
    size_t n = 0;
    for (int i = 0; i < count; ++i)
        n += iov[i].iov_len;
    size_t ok = allowed(fd, writeOffset(fd), n);
    if (ok == 0 && n > 0)
        return -1;
    if (ok == n)
        return next(fd, iov, count);
    // The part that fits: whole buffers, then the piece of the one that crosses the limit.
    struct iovec cut[64];
    int m = 0;
    for (int i = 0; i < count && ok > 0 && m < 64; ++i, ++m) {
        cut[m] = iov[i];
        if (cut[m].iov_len > ok)
            cut[m].iov_len = ok;
        ok -= cut[m].iov_len;
    }
    return next(fd, cut, m);
}

#define SPH_FAULTFS_PWRITE(name)                                                                  \
    ssize_t name(int fd, const void* buf, size_t n, off_t offset) {                               \
        SPH_NEXT(ssize_t (*)(int, const void*, size_t, off_t), #name);       \
        if (!fdUnderRoot(fd) || config().pages < 0)                                               \
            return next(fd, buf, n, offset);                                                      \
        Lock lock;                                                                                \
        const size_t ok = allowed(fd, offset, n);                                                 \
        if (ok == 0 && n > 0)                                                                     \
            return -1;                                                                            \
        return next(fd, buf, ok, offset);                                                         \
    }
SPH_FAULTFS_PWRITE(pwrite)
SPH_FAULTFS_PWRITE(pwrite64)

size_t fwrite(const void* buf, size_t size, size_t count, FILE* f) {
    SPH_NEXT(size_t (*)(const void*, size_t, size_t, FILE*), "fwrite");
    if (size == 0 || count == 0 || config().pages < 0 || !fdUnderRoot(fileno(f)))
        return next(buf, size, count, f);
    Lock lock;
    fflush(f);
    const size_t n = size * count;
    const size_t ok = allowed(fileno(f), writeOffset(fileno(f)), n);
    if (ok < n) {
        // What fits, then the stream's error flag, as a failed write sets it.
        const size_t whole = ok / size;
        const size_t done = whole > 0 ? next(buf, size, whole, f) : 0;
        fflush(f);
        errno = ENOSPC;
        f->_flags |= 0x20; // _IO_ERR_SEEN: ferror(f) is true from now on
        return done;
    }
    return next(buf, size, count, f);
}

#define SPH_FAULTFS_FTRUNCATE(name, off_type)                                                     \
    int name(int fd, off_type length) {                                                           \
        SPH_NEXT(int (*)(int, off_type), #name);                             \
        if (fdUnderRoot(fd) && config().pages >= 0) {                                             \
            Lock lock;                                                                            \
            const long long end = roomEnd(fd);                                                    \
            if (end >= 0 && length > end) {                                                       \
                errno = ENOSPC;                                                                   \
                return -1;                                                                        \
            }                                                                                     \
        }                                                                                         \
        return next(fd, length);                                                                  \
    }
SPH_FAULTFS_FTRUNCATE(ftruncate, off_t)
SPH_FAULTFS_FTRUNCATE(ftruncate64, off64_t)

int posix_fallocate(int fd, off_t offset, off_t length) {
    SPH_NEXT(int (*)(int, off_t, off_t), "posix_fallocate");
    if (fdUnderRoot(fd) && config().pages >= 0) {
        Lock lock;
        const long long end = roomEnd(fd);
        if (end >= 0 && offset + length > end)
            return ENOSPC;
    }
    return next(fd, offset, length);
}

int fallocate(int fd, int mode, off_t offset, off_t length) {
    SPH_NEXT(int (*)(int, int, off_t, off_t), "fallocate");
    if (fdUnderRoot(fd) && config().pages >= 0) {
        Lock lock;
        const long long end = roomEnd(fd);
        if (end >= 0 && offset + length > end) {
            errno = ENOSPC;
            return -1;
        }
    }
    return next(fd, mode, offset, length);
}

// --- the folder's entries (read-only) --------------------------------------------------------

int mkdir(const char* path, mode_t mode) {
    SPH_NEXT(int (*)(const char*, mode_t), "mkdir");
    if (config().readOnly && pathUnderRoot(AT_FDCWD, path)) {
        errno = exists(AT_FDCWD, path) ? EEXIST : EROFS;
        return -1;
    }
    return next(path, mode);
}

int mkdirat(int dirfd, const char* path, mode_t mode) {
    SPH_NEXT(int (*)(int, const char*, mode_t), "mkdirat");
    if (config().readOnly && pathUnderRoot(dirfd, path)) {
        errno = exists(dirfd, path) ? EEXIST : EROFS;
        return -1;
    }
    return next(dirfd, path, mode);
}

int rename(const char* from, const char* to) {
    SPH_NEXT(int (*)(const char*, const char*), "rename");
    if (refuseChange(AT_FDCWD, from) || refuseChange(AT_FDCWD, to))
        return -1;
    return next(from, to);
}

int renameat(int fromfd, const char* from, int tofd, const char* to) {
    SPH_NEXT(int (*)(int, const char*, int, const char*), "renameat");
    if (refuseChange(fromfd, from) || refuseChange(tofd, to))
        return -1;
    return next(fromfd, from, tofd, to);
}

int renameat2(int fromfd, const char* from, int tofd, const char* to, unsigned flags) {
    SPH_NEXT(int (*)(int, const char*, int, const char*, unsigned), "renameat2");
    if (refuseChange(fromfd, from) || refuseChange(tofd, to))
        return -1;
    return next(fromfd, from, tofd, to, flags);
}

int link(const char* from, const char* to) {
    SPH_NEXT(int (*)(const char*, const char*), "link");
    if (refuseChange(AT_FDCWD, to))
        return -1;
    return next(from, to);
}

int linkat(int fromfd, const char* from, int tofd, const char* to, int flags) {
    SPH_NEXT(int (*)(int, const char*, int, const char*, int), "linkat");
    if (refuseChange(tofd, to))
        return -1;
    return next(fromfd, from, tofd, to, flags);
}

int symlink(const char* target, const char* path) {
    SPH_NEXT(int (*)(const char*, const char*), "symlink");
    if (refuseChange(AT_FDCWD, path))
        return -1;
    return next(target, path);
}

int unlink(const char* path) {
    SPH_NEXT(int (*)(const char*), "unlink");
    if (refuseChange(AT_FDCWD, path))
        return -1;
    return next(path);
}

int unlinkat(int dirfd, const char* path, int flags) {
    SPH_NEXT(int (*)(int, const char*, int), "unlinkat");
    if (refuseChange(dirfd, path))
        return -1;
    return next(dirfd, path, flags);
}

int rmdir(const char* path) {
    SPH_NEXT(int (*)(const char*), "rmdir");
    if (refuseChange(AT_FDCWD, path))
        return -1;
    return next(path);
}

int remove(const char* path) {
    SPH_NEXT(int (*)(const char*), "remove");
    if (refuseChange(AT_FDCWD, path))
        return -1;
    return next(path);
}

#define SPH_FAULTFS_TRUNCATE(name, off_type)                                                      \
    int name(const char* path, off_type length) {                                                 \
        SPH_NEXT(int (*)(const char*, off_type), #name);                     \
        if (refuseChange(AT_FDCWD, path))                                                         \
            return -1;                                                                            \
        return next(path, length);                                                                \
    }
SPH_FAULTFS_TRUNCATE(truncate, off_t)
SPH_FAULTFS_TRUNCATE(truncate64, off64_t)

} // extern "C"
