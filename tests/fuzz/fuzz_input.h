/* fuzz_input.h -- the readers take file names, so each input is written to
 * one private temporary file (in /dev/shm when there is one) and read back. */
#ifndef AB_FUZZ_INPUT_H
#define AB_FUZZ_INPUT_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Path of a file holding data[0..size), valid until the next call. */
static const char *fuzz_file(const uint8_t *data, size_t size, const char *suffix) {
  static char path[256];
  if (!path[0]) {
    const char *dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    snprintf(path, sizeof path, "%s/autobal-fuzz.%ld%s", dir, (long)getpid(), suffix);
  }
  FILE *f = fopen(path, "wb");
  if (!f) abort();
  if (size && fwrite(data, 1, size, f) != size) abort();
  fclose(f);
  return path;
}

#endif
