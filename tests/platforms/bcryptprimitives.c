/* Test-only stand-in for Windows' bcryptprimitives.dll, which Debian's
 * Wine 8.0 lacks. Rust's std imports ProcessPrng from it (for HashMap
 * seeds); real Windows 10 and later ship it, so the FMU does not need this:
 * only Wine does. ProcessPrng fills the buffer; here it forwards
 * to advapi32's RtlGenRandom (SystemFunction036), which Wine has. */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG chunk = length > 0x10000000 ? 0x10000000 : (ULONG)length;
        if (!SystemFunction036(data, chunk)) return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
