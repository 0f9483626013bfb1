// Executes a permanently undefined instruction. tests/firmware runs this image to prove that a
// crash under QEMU is reported (fault registers and PC over semihosting) and ends the run with
// the fault exit status instead of hanging or passing.
int main() {
  __asm__ volatile("udf #0");
  return 0;
}
