/*
 * Test-only stand-in for bcryptprimitives.dll, which Debian's Wine 8 lacks and Rust's std
 * imports on Windows 10+ for ProcessPrng (docs/platforms.md, "Wine"). It forwards to
 * RtlGenRandom (SystemFunction036 of advapi32). Built by tests/platforms/wine.rs into the
 * Wine host's folder only; never packaged into the FMU.
 */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG chunk = length > 0x40000000 ? 0x40000000 : (ULONG)length;
        if (!SystemFunction036(data, chunk)) {
            return FALSE;
        }
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
