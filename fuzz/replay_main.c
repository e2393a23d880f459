/* Replays inputs through the libFuzzer harness without libFuzzer (ctest fuzz.regressions.<real>,
 * built with the project's compiler, sanitized in the AUVMPC_SANITIZE build):
 *   fuzz_replay_double FILE_OR_DIRECTORY...
 * Each file is one input; a directory stands for the files in it. A failed check aborts. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "auvmpc/config.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Largest input replayed (the fuzz runs use -max_len=2048). */
#define INPUT_MAX 65536

static int replay_file(const char *path)
{
    static uint8_t buffer[INPUT_MAX];
    size_t size;
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        fprintf(stderr, "cannot open %s\n", path);
        return 1;
    }
    size = fread(buffer, 1, sizeof buffer, f);
    fclose(f);
    (void)LLVMFuzzerTestOneInput(buffer, size);
    return 0;
}

static int name_before(const void *a, const void *b)
{
    return strcmp(*(const char *const *)a, *(const char *const *)b);
}

/* The regular files of a directory, in name order (so runs are reproducible). */
static int replay_directory(const char *dir, int *count)
{
    static char *names[65536];
    char path[4096];
    int n = 0, i, failures = 0;
    struct dirent *e;
    DIR *d = opendir(dir);
    if (d == NULL) {
        fprintf(stderr, "cannot open directory %s\n", dir);
        return 1;
    }
    while ((e = readdir(d)) != NULL && n < (int)(sizeof names / sizeof names[0])) {
        struct stat st;
        if (e->d_name[0] == '.') {
            continue;
        }
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        if (stat(path, &st) == 0 && S_ISREG(st.st_mode)) {
            names[n] = malloc(strlen(path) + 1);
            if (names[n] == NULL) {
                break;
            }
            strcpy(names[n], path);
            ++n;
        }
    }
    closedir(d);
    qsort(names, (size_t)n, sizeof names[0], name_before);
    for (i = 0; i < n; ++i) {
        failures += replay_file(names[i]);
        free(names[i]);
    }
    *count += n;
    return failures;
}

int main(int argc, char **argv)
{
    int i, failures = 0, count = 0;
    for (i = 1; i < argc; ++i) {
        struct stat st;
        if (stat(argv[i], &st) == 0 && S_ISDIR(st.st_mode)) {
            failures += replay_directory(argv[i], &count);
        } else {
            failures += replay_file(argv[i]);
            ++count;
        }
    }
    printf("fuzz replay [%s]: %d inputs, %d unreadable\n", AUVMPC_REAL_NAME, count, failures);
    return failures == 0 ? 0 : 1;
}
