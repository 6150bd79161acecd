/* A full disk, for tests (LD_PRELOAD): a file opened for writing whose path contains
 * $FULL_DISK_AT is opened on /dev/full instead, where every write fails with ENOSPC ("No space
 * left on device"), as on a full disk. The first $FULL_DISK_SKIP such opens (default 0) go
 * through, so that a test can fail the second checkpoint of a run and keep its first. */
#include <dlfcn.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

extern "C" {

static const char* redirected(const char* path, int flags) {
  static int matches = 0;
  const char* at = getenv("FULL_DISK_AT");
  if (!path || !at || !*at || !(flags & (O_WRONLY | O_RDWR)) || !strstr(path, at)) return path;
  const char* skip = getenv("FULL_DISK_SKIP");
  return matches++ < (skip ? atoi(skip) : 0) ? path : "/dev/full";
}


#define FORWARD_OPEN(name)                                                        \
  int name(const char* path, int flags, ...) {                                    \
    static int (*real)(const char*, int, ...);                                    \
    va_list args;                                                                 \
    va_start(args, flags);                                                        \
    const mode_t mode = (flags & (O_CREAT | O_TMPFILE)) ? va_arg(args, mode_t) : 0;                                     \
    va_end(args);                                                                 \
    if (!real) real = (int (*)(const char*, int, ...))dlsym(RTLD_NEXT, #name);    \
    return real(redirected(path, flags), flags, mode);                            \
  }
FORWARD_OPEN(open)
FORWARD_OPEN(open64)

#define FORWARD_OPENAT(name)                                                           \
  int name(int dir, const char* path, int flags, ...) {                                \
    static int (*real)(int, const char*, int, ...);                                    \
    va_list args;                                                                      \
    va_start(args, flags);                                                             \
    const mode_t mode = (flags & (O_CREAT | O_TMPFILE)) ? va_arg(args, mode_t) : 0;                                          \
    va_end(args);                                                                      \
    if (!real) real = (int (*)(int, const char*, int, ...))dlsym(RTLD_NEXT, #name);    \
    return real(dir, redirected(path, flags), flags, mode);                            \
  }
FORWARD_OPENAT(openat)
FORWARD_OPENAT(openat64)

}  // extern "C"
