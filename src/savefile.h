/* Writing a whole file safely (saved models): the bytes go to a temporary file in the same folder,
   every write, flush, sync and close is checked, and only a complete file is renamed over the
   target, so a failure (full disk, quota, read-only folder) never leaves a truncated file. */
#ifndef FERRO_SAVEFILE_H
#define FERRO_SAVEFILE_H

#include <stddef.h>

// writes len bytes of data to path as described above; the target must be a regular file or
// absent (never a device or a folder). On error returns FE_ERROR with a message naming path.
int fe_saveFile(const char *path, const char *data, size_t len, char *err, size_t errlen);

// fe_saveFile with flags: FE_SAVE_NOSYNC leaves out the fsync (still a whole file or none after a
// killed process; after a crash of the machine the file may be empty or short, so only for files
// the reader checks whole, as a campaign's case results)
enum { FE_SAVE_NOSYNC = 1 };
int fe_saveFileFlags(const char *path, const char *data, size_t len, int flags, char *err, size_t errlen);

#endif
