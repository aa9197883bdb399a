/* glmark2-grab: an LD_PRELOAD shim that saves glmark2's first frames as PNG (frame 1 is drawn at
 * rotation ~0, the angle glmark2 validates), so docs/performance.md can show glmark2's image
 * beside ours; `make bench-glmark2-grab` builds it and writes build/bench/glmark2-frame01.png.
 * glmark2 dlopen()s libGL and finds glXSwapBuffers with dlsym, so the shim wraps dlsym and hands
 * back its own swap, which reads the back buffer first.
 * Use: GRAB_FRAMES=1 GRAB_SIZE=800x600 LD_PRELOAD=$PWD/glmark2-grab.so \
 *        xvfb-run -a glmark2 --size 800x600 -b shading:shading=phong:duration=1
 * writes glmark2-frame01.png (GRAB_PREFIX changes the name's start). */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void (*SwapFn)(void *display, unsigned long drawable);
typedef void (*ReadPixelsFn)(int x, int y, int w, int h, unsigned format, unsigned type, void *out);
typedef void *(*DlsymFn)(void *handle, const char *name);

static SwapFn g_realSwap;
static ReadPixelsFn g_readPixels;
static int g_frame;

static DlsymFn realDlsym(void)
{
    static DlsymFn fn;
    if (!fn)
        fn = (DlsymFn)dlvsym(RTLD_NEXT, "dlsym", "GLIBC_2.34");
    if (!fn)
        fn = (DlsymFn)dlvsym(RTLD_NEXT, "dlsym", "GLIBC_2.2.5");
    return fn;
}

static void saveFrame(int index)
{
    int w = 800, h = 600;
    const char *size = getenv("GRAB_SIZE");
    if (size && sscanf(size, "%dx%d", &w, &h) != 2) {
        w = 800;
        h = 600;
    }
    unsigned char *pixels = malloc((size_t)w * (size_t)h * 4);
    if (!pixels)
        return;
    g_readPixels(0, 0, w, h, 0x1908 /* GL_RGBA */, 0x1401 /* GL_UNSIGNED_BYTE */, pixels);
    for (int y = 0; y < h; ++y) /* opaque: glmark2's clear alpha is 1 but some visuals drop it */
        for (int x = 0; x < w; ++x)
            pixels[((size_t)y * w + x) * 4 + 3] = 255;
    const char *prefix = getenv("GRAB_PREFIX");
    char name[512];
    snprintf(name, sizeof name, "%sframe%02d.png", prefix ? prefix : "glmark2-", index);
    png_image image;
    memset(&image, 0, sizeof image);
    image.version = PNG_IMAGE_VERSION;
    image.width = (png_uint_32)w;
    image.height = (png_uint_32)h;
    image.format = PNG_FORMAT_RGBA;
    /* GL rows run bottom-up: a negative stride writes them top-down. */
    if (!png_image_write_to_file(&image, name, 0, pixels, -w * 4, NULL))
        fprintf(stderr, "glmark2-grab: cannot write %s: %s\n", name, image.message);
    free(pixels);
}

static void grabbingSwap(void *display, unsigned long drawable)
{
    ++g_frame;
    const char *frames = getenv("GRAB_FRAMES");
    int last = frames ? atoi(frames) : 1;
    if (g_readPixels && g_frame <= last)
        saveFrame(g_frame);
    g_realSwap(display, drawable);
}

void *dlsym(void *handle, const char *name)
{
    void *symbol = realDlsym()(handle, name);
    if (symbol && strcmp(name, "glXSwapBuffers") == 0) {
        g_realSwap = (SwapFn)symbol;
        g_readPixels = (ReadPixelsFn)realDlsym()(handle, "glReadPixels");
        return (void *)grabbingSwap;
    }
    return symbol;
}
