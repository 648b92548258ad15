/* How the guarded child's CSV rows could reach the file, measured alone
 * (docs/performance.md, table 5; crates/master/src/handoff.rs says which was
 * chosen and why). 10,001 rows of 1766 bytes (the reference system's
 * 152-column CSV) are written three ways, three times each; CPU (user +
 * system) and wall time per row are printed:
 *
 *   write(2) 256 KiB      the producing thread buffers and writes
 *   file mapped           the file MAP_SHARED, grown by ftruncate + mmap in 4 MiB chunks
 *   ring + writer thread  a 4 MiB shared ring; another thread (another core) writes it out
 *
 *   gcc -O2 -o /tmp/output-paths scripts/output-paths.c -lpthread && /tmp/output-paths /tmp/rows.csv
 */
#define _GNU_SOURCE
#include <fcntl.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#define ROW 1766
#define ROWS 10001
#define RING (4 << 20)

static char row[ROW];

static double cpu(int system_only) {
    struct rusage u;
    getrusage(RUSAGE_SELF, &u);
    double sys = u.ru_stime.tv_sec + u.ru_stime.tv_usec * 1e-6;
    return system_only ? sys : sys + u.ru_utime.tv_sec + u.ru_utime.tv_usec * 1e-6;
}

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + t.tv_nsec * 1e-9;
}

/* A new file, as the master makes one (an old one is replaced, not truncated). */
static int fresh(const char *path) {
    unlink(path);
    return open(path, O_RDWR | O_CREAT, 0644);
}

static void by_write(const char *path) {
    int fd = fresh(path);
    char *buf = malloc(300000);
    size_t n = 0;
    for (int k = 0; k < ROWS; k++) {
        memcpy(buf + n, row, ROW);
        n += ROW;
        if (n >= 262144) {
            if (write(fd, buf, n) < 0) perror("write");
            n = 0;
        }
    }
    if (write(fd, buf, n) < 0) perror("write");
    close(fd);
    free(buf);
}

static void by_mapping(const char *path) {
    int fd = fresh(path);
    size_t mapped = 0, len = 0;
    char *m = NULL;
    for (int k = 0; k < ROWS; k++) {
        if (len + ROW > mapped) {
            if (m) munmap(m, mapped);
            mapped += RING;
            if (ftruncate(fd, mapped) < 0) perror("ftruncate");
            m = mmap(NULL, mapped, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
        }
        memcpy(m + len, row, ROW);
        len += ROW;
    }
    munmap(m, mapped);
    if (ftruncate(fd, len) < 0) perror("ftruncate");
    close(fd);
}

static char *ring;
static _Atomic size_t head, tail;
static _Atomic int done;
static int out;

/* The parent's side: take what was published every 2 ms and write it. */
static void *writer(void *unused) {
    (void)unused;
    char *buf = malloc(RING);
    for (;;) {
        size_t h = atomic_load(&head), t = atomic_load(&tail);
        if (h == t) {
            if (atomic_load(&done)) break;
            usleep(2000);
            continue;
        }
        size_t n = h - t, s = t % RING, first = n < RING - s ? n : RING - s;
        memcpy(buf, ring + s, first);
        memcpy(buf + first, ring, n - first);
        if (write(out, buf, n) < 0) perror("write");
        atomic_store(&tail, h);
        usleep(2000);
    }
    free(buf);
    return NULL;
}

static void by_ring(const char *path) {
    out = fresh(path);
    int shared = memfd_create("ring", 0);
    if (ftruncate(shared, RING) < 0) perror("ftruncate");
    ring = mmap(NULL, RING, PROT_READ | PROT_WRITE, MAP_SHARED, shared, 0);
    head = tail = 0;
    done = 0;
    pthread_t thread;
    pthread_create(&thread, NULL, writer, NULL);
    for (int k = 0; k < ROWS; k++) {
        size_t h = atomic_load_explicit(&head, memory_order_relaxed);
        while (h + ROW - atomic_load(&tail) > RING) usleep(100);
        size_t s = h % RING, first = ROW < RING - s ? ROW : RING - s;
        memcpy(ring + s, row, first);
        memcpy(ring, row + first, ROW - first);
        atomic_store_explicit(&head, h + ROW, memory_order_release);
    }
    atomic_store(&done, 1);
    pthread_join(thread, NULL);
    munmap(ring, RING);
    close(shared);
    close(out);
}

int main(int argc, char **argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: %s FILE (written and rewritten)\n", argv[0]);
        return 2;
    }
    for (int i = 0; i < ROW; i++) row[i] = "0123456789.,"[i % 12];
    row[ROW - 1] = '\n';
    const char *names[] = {"write(2) 256 KiB", "file mapped", "ring + writer thread"};
    void (*ways[])(const char *) = {by_write, by_mapping, by_ring};
    for (int rep = 0; rep < 3; rep++) {
        for (int k = 0; k < 3; k++) {
            double c0 = cpu(0), s0 = cpu(1), w0 = now();
            ways[k](argv[1]);
            double c = cpu(0) - c0, s = cpu(1) - s0, w = now() - w0;
            printf("%-22s cpu %.2f us/row (system %.2f), wall %.2f us/row\n", names[k], c / ROWS * 1e6,
                   s / ROWS * 1e6, w / ROWS * 1e6);
        }
    }
    return 0;
}
