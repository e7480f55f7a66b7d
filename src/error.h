/* Error messages of the engine: functions that fail write what went wrong into a caller's buffer
   and return a status code (feStatus: FE_OK, FE_ERROR, ...; never exit, never longjmp). One buffer
   size for every message, FE_ERRLEN. */
#ifndef FERRO_ERROR_H
#define FERRO_ERROR_H

#include <stddef.h>

#define FE_ERRLEN 256   // size of every error-message buffer [bytes]

typedef enum {            // status codes of engine functions
  FE_OK = 0,
  FE_ERROR = 1,           // bad input; message in the err buffer
  FE_DIVERGED = 2,        // the integration left its sane bounds; diagnosis in d->message
  FE_INTERRUPTED = 3,     // stopped by fe_interrupt (Ctrl-C)
  FE_OFF_TRACK = 4,       // the vehicle ran past an end of the described track (d->message)
  FE_WRITE_ERROR = 5,     // the recorder could not write its file (d->message)
  FE_DERAILED = 6         // a derailment criterion was met (derail.h; d->message, d->derail_*)
} feStatus;

// formats the message into err (if err and errlen) and returns code
int fe_fail(int code, char *err, size_t errlen, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

#endif
