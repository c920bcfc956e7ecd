/* osdm.c: the command-line program (placeholder). */
int main(void) { return 0; }
