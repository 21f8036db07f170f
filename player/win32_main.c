/* win32_main: the release on Windows. A window with a wgl context, the song rendered
 * once into memory and played through waveOut, whose position is the demo's clock;
 * Escape quits, the end of the last scene ends it. No C runtime (crt_win32.c). */
#define WIN32_LEAN_AND_MEAN
#include <windows.h>
#include <mmsystem.h>
#include <stdint.h>
#include "demo.h"
#include "frozen.h"
#include "gl.h"
#include "synth.h"
#include "wav.h"

void entry(void);

static HMODULE opengl32;

/* wglGetProcAddress knows only what is newer than GL 1.1 (and some drivers answer 1, 2,
 * 3 or -1 for "no"): the 1.1 functions are opengl32.dll's own exports */
static void *get_proc(const char *name)
{
    void *p = (void *)wglGetProcAddress(name);
    if ((uintptr_t)p + 1 <= 4)
        p = (void *)GetProcAddress(opengl32, name);
    return p;
}

static void die(const char *what)
{
    ChangeDisplaySettingsA(NULL, 0);
    MessageBoxA(NULL, what, frozen.name, MB_OK | MB_ICONERROR);
    ExitProcess(1);
}

/* The start-up's progress, f of 1: a thin bar across a black screen, drawn with two clears
 * (no shader is built yet); messages are taken so that the window stays responsive, and
 * Escape quits already. */
static void progress(HDC dc, int w, int h, float f)
{
    MSG msg;
    while (PeekMessageA(&msg, NULL, 0, 0, PM_REMOVE))
        DispatchMessageA(&msg);
    if (GetAsyncKeyState(VK_ESCAPE))
        ExitProcess(0);
    gl.Disable(GL_SCISSOR_TEST);
    gl.ClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    gl.Clear(GL_COLOR_BUFFER_BIT);
    gl.Enable(GL_SCISSOR_TEST);
    gl.Scissor(w / 4, h / 2, (int)((float)(w / 2) * f) + 1, h / 180 + 1);
    gl.ClearColor(0.5f, 0.5f, 0.5f, 1.0f);
    gl.Clear(GL_COLOR_BUFFER_BIT);
    gl.Disable(GL_SCISSOR_TEST);
    SwapBuffers(dc);
}

/* a decimal number at *s ("12", "1.5"), moving *s past it */
static float number(const char **s)
{
    float v = 0.0f, scale = 0.0f;
    for (; (**s >= '0' && **s <= '9') || **s == '.'; (*s)++) {
        if (**s == '.')
            scale = 1.0f;
        else {
            v = v * 10.0f + (float)(**s - '0');
            scale *= 10.0f;
        }
    }
    return scale > 0.0f ? v / scale : v;
}

/* Command line: WxH for the size, -w windowed or -f fullscreen (without either, a box
 * asks), and for checks --time T --frames N [--fps F]: N frames from T on a fixed clock
 * (no --fps: a still at T), the audio playing from T. */
void entry(void)
{
    int w = 1280, h = 720, full = -1, frames = 0;
    float t0 = 0.0f, fps = 0.0f;
    const char *c = GetCommandLineA();
    if (*c == '"') /* skip the program's own name */
        for (c++; *c && *c++ != '"';)
            ;
    while (*c && *c != ' ')
        c++;
    while (*c) {
        while (*c == ' ')
            c++;
        if (c[0] == '-' && c[1] == 'w')
            full = 0;
        else if (c[0] == '-' && c[1] == 'f')
            full = 1;
        else if (c[0] == '-' && c[1] == '-') {
            char k = c[2] == 'f' ? c[3] : c[2]; /* --time, --frames, --fps */
            while (*c && *c != ' ')
                c++;
            while (*c == ' ')
                c++;
            float v = number(&c);
            if (k == 't')
                t0 = v;
            else if (k == 'r')
                frames = (int)v;
            else if (k == 'p')
                fps = v;
            continue;
        } else if (*c >= '0' && *c <= '9') {
            w = (int)number(&c);
            if (*c == 'x')
                c++;
            h = (int)number(&c);
            continue;
        }
        while (*c && *c != ' ')
            c++;
    }
    if (frames > 0 && full < 0)
        full = 0;
    if (full < 0) {
        int r = MessageBoxA(NULL, "Fullscreen?", frozen.name, MB_YESNOCANCEL | MB_ICONQUESTION);
        if (r == IDCANCEL)
            ExitProcess(0);
        full = r == IDYES;
    }

    if (full) {
        DEVMODEA dm = { 0 };
        dm.dmSize = sizeof dm;
        dm.dmPelsWidth = (DWORD)w;
        dm.dmPelsHeight = (DWORD)h;
        dm.dmFields = DM_PELSWIDTH | DM_PELSHEIGHT;
        if (ChangeDisplaySettingsA(&dm, CDS_FULLSCREEN) != DISP_CHANGE_SUCCESSFUL)
            die("This screen has no mode of that size: try another, or windowed (-w).");
        ShowCursor(FALSE);
    }
    /* the predefined "static" class: no class to register, no window procedure */
    HWND wnd = CreateWindowExA(0, "static", frozen.name, WS_POPUP | WS_VISIBLE, 0, 0, w, h, NULL, NULL, NULL, NULL);
    HDC dc = GetDC(wnd);
    static const PIXELFORMATDESCRIPTOR pfd = {
        sizeof pfd, 1, PFD_DRAW_TO_WINDOW | PFD_SUPPORT_OPENGL | PFD_DOUBLEBUFFER, PFD_TYPE_RGBA, 32,
        0, 0, 0, 0, 0, 0, 8, 0, 0, 0, 0, 0, 0, 24, 8, 0, PFD_MAIN_PLANE, 0, 0, 0, 0,
    };
    HGLRC rc = NULL;
    if (wnd && SetPixelFormat(dc, ChoosePixelFormat(dc, &pfd), &pfd))
        rc = wglCreateContext(dc);
    if (!rc || !wglMakeCurrent(dc, rc))
        die("No OpenGL context could be created.");
    opengl32 = GetModuleHandleA("opengl32.dll");
    if (gl_load(get_proc, NULL))
        die("OpenGL 3.3 is needed: this driver lacks some of its functions.");

    /* the whole song at start-up (a few seconds: the bar shows how far), 16-bit as the
     * editor writes it */
    song *sg = calloc(1, sizeof *sg);
    char *mem = calloc(1, sizeof(synth) + 15); /* HeapAlloc promises 8-byte alignment, the synth needs 16 */
    synth *sy = (synth *)(((uintptr_t)mem + 15) & ~(uintptr_t)15);
    if (!sg || !mem || song_from_binary(sg, frozen.song, (size_t)frozen.song_size))
        die("Out of memory.");
    int n = synth_length(sg);
    int16_t *pcm = malloc((size_t)n * 4 + 4);
    static float buf[2 * 1024];
    if (!pcm)
        die("Out of memory.");
    synth_init(sy, sg);
    for (int done = 0; done < n; done += 1024) {
        int k = n - done < 1024 ? n - done : 1024;
        if (done % (64 * 1024) == 0)
            progress(dc, w, h, (float)done / (float)n);
        synth_render(sy, buf, k);
        for (int i = 0; i < 2 * k; i++)
            pcm[2 * done + i] = wav_sample(buf[i]);
    }
    free(mem);
    progress(dc, w, h, 1.0f);

    demo *dm = demo_open(&(demo_desc){ .width = w, .height = h });
    if (!dm)
        die("A shader did not compile: this driver cannot run the demo.");

    int first = (int)(t0 * SYNTH_RATE);
    if (first > n)
        first = n;
    static WAVEFORMATEX wf = { WAVE_FORMAT_PCM, 2, SYNTH_RATE, SYNTH_RATE * 4, 4, 16, 0 };
    static WAVEHDR hdr;
    HWAVEOUT wo;
    if (waveOutOpen(&wo, WAVE_MAPPER, &wf, 0, 0, CALLBACK_NULL) != MMSYSERR_NOERROR)
        die("No audio device could be opened.");
    hdr.lpData = (LPSTR)(pcm + 2 * first);
    hdr.dwBufferLength = (DWORD)(n - first) * 4;
    waveOutPrepareHeader(wo, &hdr, sizeof hdr);
    waveOutWrite(wo, &hdr, sizeof hdr);

    float len = demo_length(dm);
    for (int frame = 0;; frame++) {
        MSG msg;
        while (PeekMessageA(&msg, NULL, 0, 0, PM_REMOVE))
            DispatchMessageA(&msg);
        if (GetAsyncKeyState(VK_ESCAPE))
            break;
        float t;
        if (frames > 0) {
            if (frame >= frames)
                break;
            t = fps > 0.0f ? t0 + (float)frame / fps : t0;
        } else {
            MMTIME mt;
            mt.wType = TIME_SAMPLES;
            waveOutGetPosition(wo, &mt, sizeof mt);
            t = (float)(first + (int)mt.u.sample) / SYNTH_RATE;
            if (t >= len)
                break;
        }
        demo_frame(dm, t);
        SwapBuffers(dc);
    }
    waveOutReset(wo);
    if (full)
        ChangeDisplaySettingsA(NULL, 0);
    ExitProcess(0);
}
