/* fsio: POSIX file access for the editor host. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <dirent.h>
#include <unistd.h>
#include "fsio.h"

char *fsio_read(void *user, const char *path, size_t *len)
{
    (void)user;
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    struct stat st;
    if (fstat(fileno(f), &st) || !S_ISREG(st.st_mode) || st.st_size > 64 * 1024 * 1024) {
        fclose(f);
        return NULL;
    }
    size_t n = (size_t)st.st_size;
    char *buf = malloc(n + 1);
    if (buf && fread(buf, 1, n, f) != n) {
        free(buf);
        buf = NULL;
    }
    fclose(f);
    if (!buf)
        return NULL;
    buf[n] = 0;
    if (len)
        *len = n;
    return buf;
}

const char *fsio_default_project(void)
{
    static char dir[PATH_MAX];
    char exe[PATH_MAX], cwd[PATH_MAX], probe[PATH_MAX + 32];
    /* installed (make install): the bundled demo is PREFIX/share/hotloop/demo */
    snprintf(probe, sizeof probe, "%s/demo/project.ini", fsio_hotloop_dir());
    if (!access(probe, R_OK) && realpath(fsio_hotloop_dir(), exe)) {
        snprintf(dir, sizeof dir, "%.*s/demo", PATH_MAX - 8, exe);
        return dir;
    }
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n <= 0)
        return ".";
    exe[n] = 0;
    /* walk up from the binary (build/hotloop, build/san/hotloop) to the project */
    for (int up = 0; up < 4; up++) {
        char *slash = strrchr(exe, '/');
        if (!slash || slash == exe)
            return ".";
        *slash = 0;
        snprintf(probe, sizeof probe, "%s/project.ini", exe);
        if (!access(probe, F_OK))
            break;
    }
    if (getcwd(cwd, sizeof cwd)) {
        size_t c = strlen(cwd);
        if (!strcmp(cwd, exe))
            return ".";
        if (!strncmp(cwd, exe, c) && exe[c] == '/') {
            snprintf(dir, sizeof dir, "%s", exe + c + 1);
            return dir;
        }
    }
    snprintf(dir, sizeof dir, "%s", exe);
    return dir;
}

int fsio_mkdir_p(const char *dir)
{
    char tmp[PATH_MAX];
    snprintf(tmp, sizeof tmp, "%s", dir);
    for (char *p = tmp + 1; *p; p++)
        if (*p == '/') {
            *p = 0;
            if (mkdir(tmp, 0755) && errno != EEXIST)
                return -1;
            *p = '/';
        }
    if (mkdir(tmp, 0755) && errno != EEXIST)
        return -1;
    return 0;
}

const char *fsio_hotloop_dir(void)
{
    static char dir[PATH_MAX + 32];
    if (dir[0])
        return dir;
    const char *env = getenv("HOTLOOP_HOME");
    char probe[PATH_MAX + 32];
    if (env && env[0]) {
        snprintf(dir, sizeof dir, "%s", env);
        return dir;
    }
    char exe[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n <= 0)
        return snprintf(dir, sizeof dir, "."), dir;
    exe[n] = 0;
    char *slash = strrchr(exe, '/');
    if (slash)
        *slash = 0;
    /* installed: PREFIX/bin/hotloop beside PREFIX/share/hotloop */
    snprintf(probe, sizeof probe, "%s/../share/hotloop/engine/scene.h", exe);
    if (!access(probe, R_OK)) {
        snprintf(dir, sizeof dir, "%s/../share/hotloop", exe);
        return dir;
    }
    /* in its repository: build/hotloop, build/san/hotloop */
    for (int up = 0; up < 4; up++) {
        snprintf(probe, sizeof probe, "%s/engine/scene.h", exe);
        if (!access(probe, R_OK)) {
            snprintf(dir, sizeof dir, "%s", exe);
            return dir;
        }
        slash = strrchr(exe, '/');
        if (!slash || slash == exe)
            break;
        *slash = 0;
    }
    return snprintf(dir, sizeof dir, "."), dir;
}

int fsio_write(const char *path, const void *data, size_t len)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return -1;
    int bad = fwrite(data, 1, len, f) != len;
    bad |= fclose(f) != 0;
    return bad ? -1 : 0;
}

int fsio_dir_state(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        return errno == ENOENT ? 0 : errno == ENOTDIR ? -2 : -1;
    int n = 0;
    struct dirent *de;
    while ((de = readdir(d)))
        if (strcmp(de->d_name, ".") && strcmp(de->d_name, ".."))
            n++;
    closedir(d);
    return n ? 2 : 1;
}

int fsio_copy_tree(const char *from, const char *to, char *failed, size_t n)
{
    DIR *d = opendir(from);
    if (!d) {
        snprintf(failed, n, "%s", from);
        return -1;
    }
    if (fsio_mkdir_p(to)) {
        snprintf(failed, n, "%s", to);
        closedir(d);
        return -1;
    }
    int rc = 0;
    struct dirent *de;
    while (!rc && (de = readdir(d))) {
        if (!strcmp(de->d_name, ".") || !strcmp(de->d_name, ".."))
            continue;
        char src[PATH_MAX], dst[PATH_MAX];
        snprintf(src, sizeof src, "%s/%s", from, de->d_name);
        snprintf(dst, sizeof dst, "%s/%s", to, de->d_name);
        struct stat st;
        if (stat(src, &st)) {
            snprintf(failed, n, "%s", src);
            rc = -1;
        } else if (S_ISDIR(st.st_mode)) {
            rc = fsio_copy_tree(src, dst, failed, n);
        } else {
            size_t len = 0;
            char *data = fsio_read(NULL, src, &len);
            if (!data || fsio_write(dst, data, len)) {
                snprintf(failed, n, "%s", data ? dst : src);
                rc = -1;
            }
            free(data);
        }
    }
    closedir(d);
    return rc;
}
