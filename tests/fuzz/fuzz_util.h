/* Shared by the fuzz harnesses: the input written to a private temporary file, since the readers
   take a path (as the binding calls them). */
#ifndef FERRO_FUZZ_UTIL_H
#define FERRO_FUZZ_UTIL_H

#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

/* writes data to $TMPDIR/ferro-fuzz-<name>-<pid>.txt; returns its path (static) or NULL */
static const char *fuzz_file(const char *name, const unsigned char *data, size_t size) {
  static char path[512];
  const char *dir = getenv("TMPDIR");
  snprintf(path, sizeof path, "%s/ferro-fuzz-%s-%ld.txt", dir && *dir ? dir : "/tmp", name, (long)getpid());
  FILE *f = fopen(path, "wb");
  if (!f) return NULL;
  size_t k = fwrite(data, 1, size, f);
  if (fclose(f) != 0 || k != size) return NULL;
  return path;
}

#endif
