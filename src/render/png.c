/* PNG through libpng: encoding to memory (so files are written atomically like every other
 * output), and reading back for the tests. Compression is the fastest zlib level with the Sub
 * filter: the pictures are smooth gradients that Sub predicts well, and at the default level
 * encoding cost several times the drawing. */
#include <png.h>
#include <setjmp.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "hands/render.h"

typedef struct membuf {
    unsigned char *data;
    size_t size, cap;
    int failed;
} membuf;

static void write_mem(png_structp png, png_bytep bytes, png_size_t n)
{
    membuf *m = png_get_io_ptr(png);
    if (m->failed)
        return;
    if (m->size + n > m->cap) {
        size_t cap = m->cap ? m->cap : 65536;
        while (cap < m->size + n)
            cap *= 2;
        unsigned char *d = realloc(m->data, cap);
        if (!d) {
            m->failed = 1;
            png_error(png, "no memory");
        }
        m->data = d, m->cap = cap;
    }
    memcpy(m->data + m->size, bytes, n);
    m->size += n;
}

static void flush_mem(png_structp png) { (void)png; }

/* libpng reports errors by longjmp; the message goes nowhere (the library never prints). */
static void quiet(png_structp png, png_const_charp msg)
{
    (void)msg;
    png_longjmp(png, 1);
}
static void quiet_warning(png_structp png, png_const_charp msg) { (void)png, (void)msg; }

/* The rows, written with setjmp in a function of its own so no local is clobbered by longjmp. */
static int encode_rows(png_structp png, png_infop info, const unsigned char *rgb, int w, int h, membuf *m)
{
    if (setjmp(png_jmpbuf(png)))
        return -1;
    png_set_write_fn(png, m, write_mem, flush_mem);
    png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, 1);
    png_set_filter(png, 0, PNG_FILTER_SUB);
    png_write_info(png, info);
    for (int y = 0; y < h; y++)
        png_write_row(png, (png_const_bytep)(rgb + 3 * (size_t)w * y));
    png_write_end(png, info);
    return 0;
}

hands_status hands_png_encode(const unsigned char *rgb, int width, int height, unsigned char **data, size_t *size,
                              hands_error *err)
{
    if (!rgb || !data || !size || width < 1 || height < 1 || width > 1 << 20 || height > 1 << 20)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "PNG: bad picture (%d x %d) or NULL output", width,
                           height);
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, quiet, quiet_warning);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    if (!info) {
        png_destroy_write_struct(&png, NULL);
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "PNG: no memory");
    }
    membuf m = {0};
    int rc = encode_rows(png, info, rgb, width, height, &m);
    png_destroy_write_struct(&png, &info);
    if (rc != 0) {
        free(m.data);
        return m.failed ? hands__fail(err, HANDS_ERR_NO_MEMORY, "PNG: no memory")
                        : hands__fail(err, HANDS_ERR_INTERNAL, "PNG: libpng failed to encode");
    }
    *data = m.data;
    *size = m.size;
    return HANDS_OK;
}

hands_status hands_png_write(const char *path, const unsigned char *rgb, int width, int height, hands_error *err)
{
    if (!path)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "PNG: NULL path");
    unsigned char *data = NULL;
    size_t size = 0;
    hands_status st = hands_png_encode(rgb, width, height, &data, &size, err);
    if (st == HANDS_OK)
        st = hands_file_write_atomic(path, data, size, err);
    free(data);
    return st;
}

/* ---- reading ---- */

typedef struct rdbuf {
    const unsigned char *data;
    size_t size, at;
} rdbuf;

static void read_mem(png_structp png, png_bytep out, png_size_t n)
{
    rdbuf *b = png_get_io_ptr(png);
    if (b->at + n > b->size)
        png_error(png, "truncated");
    memcpy(out, b->data + b->at, n);
    b->at += n;
}

static int decode(png_structp png, png_infop info, rdbuf *b, unsigned char **rgb, int *w, int *h)
{
    if (setjmp(png_jmpbuf(png)))
        return -1;
    png_set_read_fn(png, b, read_mem);
    png_read_info(png, info);
    png_set_strip_16(png);
    png_set_palette_to_rgb(png);
    png_set_gray_to_rgb(png);
    png_set_strip_alpha(png);
    png_read_update_info(png, info);
    int width = (int)png_get_image_width(png, info), height = (int)png_get_image_height(png, info);
    if (png_get_rowbytes(png, info) != 3 * (size_t)width)
        return -1;
    *rgb = malloc(3 * (size_t)width * (size_t)height);
    if (!*rgb)
        return -2;
    for (int y = 0; y < height; y++)
        png_read_row(png, *rgb + 3 * (size_t)width * y, NULL);
    *w = width, *h = height;
    return 0;
}

hands_status hands_png_read(const char *path, unsigned char **rgb, int *width, int *height, hands_error *err)
{
    if (!path || !rgb || !width || !height)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "PNG: NULL argument");
    char *data = NULL;
    size_t size = 0;
    hands_status st = hands_file_read(path, (size_t)1 << 30, &data, &size, err);
    if (st != HANDS_OK)
        return st;
    if (size < 8 || png_sig_cmp((png_const_bytep)data, 0, 8)) {
        free(data);
        return hands__fail(err, HANDS_ERR_PARSE, "%s: not a PNG file", path);
    }
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, quiet, quiet_warning);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    rdbuf b = {(const unsigned char *)data, size, 0};
    unsigned char *pix = NULL;
    int rc = info ? decode(png, info, &b, &pix, width, height) : -2;
    png_destroy_read_struct(&png, &info, NULL);
    free(data);
    if (rc != 0) {
        free(pix);
        return rc == -2 ? hands__fail(err, HANDS_ERR_NO_MEMORY, "PNG: no memory")
                        : hands__fail(err, HANDS_ERR_PARSE, "%s: a PNG libpng cannot read", path);
    }
    *rgb = pix;
    return HANDS_OK;
}
