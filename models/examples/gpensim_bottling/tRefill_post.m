function [] = tRefill_post(transition)
release();
